"""The fair benchmark's protocols: the grid on tuning seeds and tuning episodes, the choice, and the
evaluation on seeds 0-9 and held-out episodes."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from torch import nn

from benchmarks import configs, protocols, report
from benchmarks.configs import HELD_OUT_EPISODES, THESIS_METHODS, TUNING_EPISODES
from benchmarks.records import load_runs, save_run
from tests.helpers import FakeModel

TASK = "ThesisTracking-v0"


def test_every_row_has_a_grid_of_the_same_size():
    for method in (*THESIS_METHODS, *protocols.AS_RAN_BASELINES):
        points = protocols.grid_points(method)
        assert len(points) == protocols.GRID_SIZE
        assert len({json.dumps(values, sort_keys=True) for values in points.values()}) == protocols.GRID_SIZE


def test_the_grid_runs_on_tuning_seeds_and_tuning_episodes():
    specs = protocols.grid_specs("as-ran", TASK, ("CAI", "TD3"))
    assert len(specs) == 3 * protocols.GRID_SIZE * len(protocols.TUNING_SEEDS)  # CAI's two explorations and TD3
    assert {spec.seed for spec in specs} == set(protocols.TUNING_SEEDS) and min(protocols.TUNING_SEEDS) >= 100
    assert {spec.eval_seed for spec in specs} == {TUNING_EPISODES}
    assert {spec.eval_every for spec in specs} == {spec.steps for spec in specs}  # scored once, at the end
    assert len({spec.run_id for spec in specs}) == len(specs) and len({spec.fingerprint() for spec in specs}) == len(
        specs
    )


@pytest.mark.parametrize("method", list(THESIS_METHODS))
def test_the_thesis_rows_use_the_thesis_choices(method):
    """σ = 0.1 fixed, ε from 1 to 0.01, constant rates, one-step targets, thesis mode; per method its own rule."""
    for spec in protocols.grid_specs("as-ran", TASK, (method,)):
        entry = spec.hyperparams
        assert entry["online"] is True and entry["n_steps"] == 1 and entry["tau"] is None
        assert entry["exploration_std"] == 0.1
        assert (entry["exploration_initial_eps"], entry["exploration_final_eps"]) == (1.0, 0.01)
        assert all(isinstance(entry[key], float) for key in ("learning_rate", "reward_scale"))  # no schedule
    entry = protocols.grid_specs("as-ran", TASK, (method,))[0].hyperparams
    assert ("actor_output='linear'" in entry["policy_kwargs"]) == method.startswith("ADHDP")
    assert (entry.get("actor_rule") == "normalized") == method.startswith("IA")
    assert (entry.get("actor_update_probability") == "delayed") == method.endswith("-delayed")
    if method == "WF":
        assert entry["advantage_scaling"] == 1.0 and entry["online_target_tau"] is None


def _fake_grid(tmp_path, scores):
    """Records for CAI gaussian's grid on TASK with the given final scores by point (None: diverged)."""
    specs = [s for s in protocols.grid_specs("as-ran", TASK, ("CAI",)) if s.exploration == "gaussian"]
    for spec in specs:
        score = scores[spec.point]
        save_run(
            tmp_path / "grid",
            {"run_id": spec.run_id, "fingerprint": spec.fingerprint(), "point": spec.point, "seed": spec.seed,
             "failed": "FloatingPointError" if score is None else None, "final_score": score},
        )  # fmt: skip
    return specs


def test_the_choice_is_the_best_mean_on_tuning_episodes_and_a_diverged_point_never_wins(tmp_path):
    scores = {f"p{i}": -1.0 - i / 10 for i in range(protocols.GRID_SIZE)}
    scores["p5"], scores["p6"] = -0.2, None
    _fake_grid(tmp_path, scores)
    chosen = protocols.choose("as-ran", TASK, ("CAI",), tmp_path)
    row = chosen[TASK]["CAI gaussian thesis"]
    assert row["point"] == "p5" and row["values"] == protocols.grid_points("CAI")["p5"]
    assert row["means"]["p6"] is None
    assert "CAI epsilon_greedy thesis" not in chosen[TASK]  # its grid has no runs: not chosen
    assert json.loads((tmp_path / "chosen.json").read_text()) == chosen


def test_a_grid_with_a_stale_run_is_not_chosen_from(tmp_path):
    specs = _fake_grid(tmp_path, {f"p{i}": -1.0 for i in range(protocols.GRID_SIZE)})
    stale = load_runs(tmp_path / "grid")[0]
    save_run(tmp_path / "grid", {**stale, "fingerprint": "0" * 16})
    assert specs and protocols.choose("as-ran", TASK, ("CAI",), tmp_path) == {}


def test_the_evaluation_runs_the_chosen_values_on_seeds_0_to_9_and_held_out_episodes(tmp_path):
    scores = {f"p{i}": -1.0 for i in range(protocols.GRID_SIZE)}
    scores["p3"] = 0.0
    _fake_grid(tmp_path, scores)
    protocols.choose("as-ran", TASK, ("CAI",), tmp_path)
    specs = protocols.evaluation_specs("as-ran", TASK, ("CAI",), tmp_path)
    assert [spec.seed for spec in specs] == list(range(10))
    assert {spec.eval_seed for spec in specs} == {HELD_OUT_EPISODES}
    assert {spec.final_episodes for spec in specs} == {protocols.FINAL_EPISODES} and protocols.FINAL_EPISODES >= 100
    assert all(spec.point is None and spec.label == "CAI gaussian thesis" for spec in specs)
    values = protocols.grid_points("CAI")["p3"]
    assert all({k: spec.hyperparams[k] for k in values} == values for spec in specs)


def test_a_protocol_end_to_end_on_a_tiny_budget(tmp_path, monkeypatch):
    """Grid, choice and evaluation on a copy of the files with 200 steps a run: the evaluation's last score
    is the mean of 100 held-out episodes, and the references are scored on the same episodes."""
    files = tmp_path / "hyperparams"
    shutil.copytree(protocols.HYPERPARAMS / "as-ran", files / "as-ran")
    path = files / "as-ran" / "thesis" / "cai.yml"
    path.write_text(path.read_text().replace("n_timesteps: 100000", "n_timesteps: 200"))
    monkeypatch.setattr(protocols, "HYPERPARAMS", files)
    monkeypatch.setattr(protocols, "GRIDS", {**protocols.GRIDS, "actor and critic": {"learning_rate": [0.01, 0.1]}})
    monkeypatch.setattr(protocols, "GRID_SIZE", 2)
    monkeypatch.setattr(protocols, "EVALUATION_SEEDS", (0,))
    monkeypatch.setattr(configs, "EVALUATION_SEEDS", (0,))  # what the report expects
    monkeypatch.setattr(protocols, "EXPLORATIONS", ("gaussian",))
    results = tmp_path / "results"
    protocols.main(["as-ran", "--tasks", TASK, "--methods", "CAI", "--results", str(results), "--jobs", "1"])
    grid = load_runs(results / "grid")
    assert sorted(run["point"] for run in grid) == ["p0", "p1"] and all(len(run["final_scores"]) == 10 for run in grid)
    (evaluation,) = load_runs(results)
    assert evaluation["seed"] == 0 and evaluation["eval_seed"] == HELD_OUT_EPISODES
    assert len(evaluation["final_scores"]) == protocols.FINAL_EPISODES
    assert [point[0] for point in evaluation["curve"]] == [20 * i for i in range(1, 11)]
    references = json.loads((results / "references.json").read_text())[TASK]
    assert set(references) == {"random", "greedy pursuit", "planned pursuit"}
    assert references["planned pursuit"] > references["greedy pursuit"] > references["random"]
    assert (results / "report.md").exists()


def test_only_the_evaluation_checks_the_machine_speed(tmp_path, monkeypatch):
    """A grid run is used for its score alone, so a slower machine does not stop the grid; the evaluation,
    whose CPU-seconds are compared, keeps the check the command is given."""
    import benchmarks.harness

    checks = []
    monkeypatch.setattr(benchmarks.harness, "run_grid", lambda specs, results, jobs, max_slowdown: checks.append(
        (results.name, max_slowdown)
    ))  # fmt: skip
    monkeypatch.setattr(benchmarks.harness, "write_references", lambda *args, **kwargs: None)
    chosen = {TASK: {"CAI gaussian thesis": {"values": protocols.grid_points("CAI")["p0"]}}}
    (tmp_path / "chosen.json").write_text(json.dumps(chosen))
    protocols.run("as-ran", "grid", (TASK,), ("CAI",), tmp_path, 1, max_slowdown=1.5)
    protocols.run("as-ran", "evaluate", (TASK,), ("CAI",), tmp_path, 1, max_slowdown=1.5)
    assert checks == [("grid", 0), (tmp_path.name, 1.5)]


def test_the_cost_table_counts_runs_and_estimates_the_rest_from_the_recorded_ones(tmp_path):
    """Three of CAI gaussian's eight grid points recorded at 100 s (90 of training, 1 s an episode): the other
    five are estimated at 100 s; its evaluation at 90 s of training plus 280 held-out episodes; the ε-greedy
    row, with no run anywhere, from the task's recorded runs."""
    specs = [s for s in protocols.grid_specs("as-ran", TASK, ("CAI",)) if s.exploration == "gaussian"][:3]
    for spec in specs:
        save_run(
            tmp_path / "grid",
            {"run_id": spec.run_id, "task": TASK, "label": spec.label, "failed": None, "seconds": 100.0,
             "train_seconds": 90.0, "curve": [[100000, -1.0, 80.0]], "final_scores": [-1.0] * 10,
             "probe_cpu_seconds": [0.1, 0.1]},
        )  # fmt: skip
    lines = protocols.cost_table("as-ran", (TASK,), ("CAI",), tmp_path, tmp_path / "no-suite")
    grid, evaluation = lines[2].split(" | "), lines[3].split(" | ")
    # grid: 16 planned (2 rows x 8), 3 recorded, 300 s spent; to go: 5 x 100 s + 8 x 100 s (the other row)
    assert grid[2:] == ["16", "3", "0.1", "0.100", f"{1300 / 3600:.1f} |"]
    # evaluation: 20 runs, each 90 s + (9 x 20 + 100) episodes x 1 s
    assert evaluation[2:] == ["20", "0", "0.0", "–", f"{20 * (90 + 280) / 3600:.1f} |"]  # both rows from the grid
    assert lines[-3].startswith("| all |")


def test_a_row_estimated_from_the_reference_suite_is_scaled_by_the_machines_speed(tmp_path):
    """The suite's CAI ε-greedy runs took 100 s at a probe of 0.05 s; the protocol's runs so far were made at
    0.1 s, a machine twice as slow, so the row's eight grid runs are estimated at 200 s each."""
    run = {"task": TASK, "failed": None, "train_seconds": 90.0, "curve": [[100000, -1.0, 80.0]],
           "final_scores": [-1.0] * 10}  # fmt: skip
    for seed in range(3):
        save_run(tmp_path / "suite", {**run, "run_id": f"s{seed}", "label": "CAI epsilon_greedy thesis",
                                      "seconds": 100.0, "probe_cpu_seconds": [0.05, 0.05]})  # fmt: skip
    (spec,) = [s for s in protocols.grid_specs("as-ran", TASK, ("CAI",)) if s.exploration == "gaussian"][:1]
    save_run(tmp_path / "protocol" / "grid", {**run, "run_id": spec.run_id, "label": spec.label, "seconds": 50.0,
                                              "probe_cpu_seconds": [0.1, 0.1]})  # fmt: skip
    lines = protocols.cost_table("as-ran", (TASK,), ("CAI",), tmp_path / "protocol", tmp_path / "suite")
    # grid to go: CAI gaussian 7 x 50 s from its own run; CAI ε-greedy 8 x 100 s x 2 from the suite's
    assert lines[2].split(" | ")[-1] == f"{(7 * 50 + 8 * 200) / 3600:.1f} |"
    assert "(0.100 / 0.050 = 2.00)" in lines[-1]


def test_a_studys_trials_are_estimated_from_its_rows_mean_and_its_evaluation_from_the_chosen_trial(
    monkeypatch, tmp_path
):
    """DDPG's study has 3 trials on tracking, of 100, 100 and 1,000 s: the 5 to go there and the 8 of the
    obstacle's study, which has none, are estimated at their mean, 400 s (a median, 100 s, would put a sum of
    heavy-tailed trials far too low); its evaluation runs at the chosen trial's 1,000 s."""
    trial = {"label": "DDPG", "failed": None, "curve": []}
    records = [
        {**trial, "task": TASK, "seconds": s, "train_seconds": s, "chosen": s == 1000.0} for s in (100.0, 100.0, 1000.0)
    ]
    monkeypatch.setattr(protocols, "_trial_records", lambda tasks, methods: records)
    tasks = (TASK, "ThesisTrackingObstacle-v0")
    lines = protocols.cost_table("tuned", tasks, ("DDPG",), tmp_path, tmp_path / "no-suite")
    study, evaluation, obstacle = (line.split(" | ") for line in lines[2:5])
    assert study[1:4] == ["study", "8", "3"] and study[-1] == f"{5 * 400 / 3600:.1f} |"
    assert obstacle[1:4] == ["study", "8", "0"] and obstacle[-1] == f"{8 * 400 / 3600:.1f} |"
    # the evaluation trains the chosen trial's settings: 10 seeds at its 1,000 s
    assert evaluation[1:4] == ["evaluation", "10", "0"] and evaluation[-1] == f"{10 * 1000 / 3600:.1f} |"


# ---- the equal-budget protocol -------------------------------------------------------------


def _flag(command, name):
    return command[command.index(name) + 1]


def test_every_tuned_row_gets_the_same_study_budget():
    """The same trial count, steps, sampler, pruner (none), tuning seed and tuning episodes for every row;
    the ε-greedy rows search ε's schedule, DDPG and TD3 rl-zoo3's own space with its minibatch capped."""
    commands = {
        protocols.label(*row): protocols.study_command(row, TASK, protocols.Path("logs"))
        for row in protocols.rows((*THESIS_METHODS, *protocols.AS_RAN_BASELINES))
    }
    assert len(commands) == 16
    for name, command in commands.items():
        budget = [_flag(command, flag) for flag in ("--max-total-trials", "-n", "--n-startup-trials", "--pruner")]
        assert budget == [str(protocols.TUNED_TRIALS), "100000", str(protocols.TUNED_STARTUP_TRIALS), "none"], name
        assert [_flag(command, flag) for flag in ("--seed", "--eval-episodes", "--n-evaluations")] == ["100", "10", "1"]
    assert _flag(commands["CAI epsilon_greedy thesis"], "-params") == "exploration:'epsilon_greedy'"
    assert _flag(commands["TD3"], "--algo") == "td3" and "-params" not in commands["TD3"]
    assert _flag(commands["TD3"], "--conf-file").endswith("baselines/td3.yml")
    # DDPG's and TD3's minibatch capped at SB3's default; the thesis-mode rows have none to cap
    assert [_flag(commands[name], "--max-batch-size") for name in ("DDPG", "TD3")] == ["256", "256"]
    assert not any("--max-batch-size" in commands[name] for name in commands if name not in ("DDPG", "TD3"))


def test_the_best_trial_becomes_an_entry_that_keeps_the_trials_noise():
    """rl-zoo3's TD3 sampler adds no action noise when it draws noise_type None, so the trial ran with the
    file's: the entry must then leave the file's noise alone, not pass noise_std to TD3."""
    import optuna

    distributions = {
        "one_minus_gamma": optuna.distributions.FloatDistribution(1e-4, 0.03, log=True),
        "batch_size_pow": optuna.distributions.IntDistribution(2, 11),
        "learning_rate": optuna.distributions.FloatDistribution(1e-5, 0.002, log=True),
        "train_freq": optuna.distributions.IntDistribution(1, 10),
        "tau": optuna.distributions.FloatDistribution(0.001, 0.08, log=True),
        "noise_type": optuna.distributions.CategoricalDistribution(["ornstein-uhlenbeck", "normal", None]),
        "noise_std": optuna.distributions.FloatDistribution(0, 0.5),
        "net_arch": optuna.distributions.CategoricalDistribution(["small", "medium", "big"]),
    }
    study = optuna.create_study(direction="maximize")
    for value, noise in ((1.0, None), (2.0, "normal"), (2.0, None)):
        params = {"one_minus_gamma": 0.01, "batch_size_pow": 8, "learning_rate": 1e-3, "train_freq": 2, "tau": 0.01,
                  "noise_type": noise, "noise_std": 0.2, "net_arch": "small"}  # fmt: skip
        study.add_trial(optuna.trial.create_trial(params=params, distributions=distributions, value=value))
    best, values = protocols.best_values("td3", study)
    assert best.number == 1  # the first of the two best
    assert values["noise_type"] == "normal" and values["noise_std"] == 0.2 and values["gradient_steps"] == 2
    assert values["policy_kwargs"] == "dict(net_arch=[64, 64])" and values["batch_size"] == 256
    study.add_trial(optuna.trial.create_trial(params={**params, "noise_type": None}, distributions=distributions,
                                              value=3.0))  # fmt: skip
    assert not {"noise_type", "noise_std"} & set(protocols.best_values("td3", study)[1])


def test_the_tuned_adhdp_rows_keep_the_theses_linear_actor_output():
    """The delayed-updates claim needs the ADHDP that can diverge: its rows' studies search everything but the
    actor's output, which stays linear in every trial and in the evaluated entry."""
    import optuna

    from benchmarks.models import make_model
    from sb3_contcontrol.zoo.hyperparams_opt import sampler

    row = ("ADHDP-delayed", "gaussian", "thesis")
    command = protocols.study_command(row, TASK, protocols.Path("logs"))
    assert command[command.index("-params") + 1 :] == [
        "exploration:'gaussian'",
        "policy_kwargs:\"dict(actor_output='linear')\"",
    ]
    cai = protocols.study_command(("CAI", "gaussian", "thesis"), TASK, protocols.Path("logs"))
    assert cai[cai.index("-params") + 1 :] == ["exploration:'gaussian'"]

    study = optuna.create_study(direction="maximize", sampler=optuna.samplers.RandomSampler(seed=0))
    trial = study.ask()
    sampler("adhdp-delayed")(trial, 1, 1, {})
    study.tell(trial, 1.0)
    _, values = protocols.best_values("adhdp-delayed", study, protocols.TUNED_POLICY_KWARGS["ADHDP-delayed"])
    assert "actor_output='linear'" in values["policy_kwargs"]
    model = make_model(protocols._spec("tuned", row, TASK, 0, values, eval_episodes=1))
    assert model.policy_kwargs["actor_output"] == "linear" and not isinstance(model.policy.actor.mu[-1], nn.Tanh)


def test_the_tuned_protocol_end_to_end_on_a_tiny_budget(tmp_path, monkeypatch):
    """One study of one trial through rl-zoo3 (200 steps, ε-greedy), its choice and its evaluation: the
    evaluated model has the best trial's values, ε exploration included, and no trial was queued."""
    from benchmarks.models import make_model

    files = tmp_path / "hyperparams" / "thesis"  # laid out as the shipped files
    files.mkdir(parents=True)
    shipped = protocols.config_path("CAI", "thesis")
    (files / "cai.yml").write_text(shipped.read_text().replace("n_timesteps: 100000", "n_timesteps: 200"))
    monkeypatch.setattr(protocols, "config_path", lambda method, mode: files / "cai.yml")
    monkeypatch.setattr(protocols, "STUDIES", tmp_path / "studies")
    monkeypatch.setattr(protocols, "TUNED_TRIALS", 1)
    monkeypatch.setattr(protocols, "TUNED_STARTUP_TRIALS", 1)
    monkeypatch.setattr(protocols, "EVALUATION_SEEDS", (0,))
    monkeypatch.setattr(configs, "EVALUATION_SEEDS", (0,))  # what the report expects
    monkeypatch.setattr(protocols, "EXPLORATIONS", ("epsilon_greedy",))
    monkeypatch.chdir(tmp_path)
    results = tmp_path / "results"
    protocols.main(["tuned", "--tasks", TASK, "--methods", "CAI", "--results", str(results), "--jobs", "1"])
    row = ("CAI", "epsilon_greedy", "thesis")
    (trial,) = protocols._load_study(row, TASK).trials
    assert trial.state.name == "COMPLETE" and not {"shipped", "enqueued"} & set(trial.user_attrs)
    assert {"exploration_final_eps", "exploration_fraction"} <= set(
        trial.params
    ) and "exploration_std" not in trial.params
    assert (tmp_path / "studies" / f"{protocols.study_journal(row, TASK).name}.gz").exists()  # kept gzipped
    chosen = json.loads((results / "chosen.json").read_text())[TASK]["CAI epsilon_greedy thesis"]
    assert chosen["trial"] == 0 and chosen["tuning_score"] == trial.value and chosen["trials"] == 1
    (evaluation,) = load_runs(results)
    assert evaluation["seed"] == 0 and evaluation["eval_seed"] == HELD_OUT_EPISODES
    specs = protocols.evaluation_specs("tuned", TASK, ("CAI",), results)
    spec = next(spec for spec in specs if spec.run_id == evaluation["run_id"])
    assert report.build_report(results, figures=False).startswith("# Benchmark report: the tuned protocol")
    model = make_model(spec)
    assert model.exploration == "epsilon_greedy"
    assert model.exploration_final_eps == pytest.approx(trial.params["exploration_final_eps"])
    assert model.gamma == pytest.approx(1 - trial.params["one_minus_gamma"])


_HANGING_STUDY = """
import os, sys, time
from pathlib import Path
import optuna
path, name, ready = sys.argv[1:]
storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(path))
optuna.create_study(storage=storage, study_name=name, direction="maximize", load_if_exists=True).ask()
Path(ready).write_text(str(os.getpid()))
time.sleep(300)
"""

_DRIVERS = {
    "protocols": """
import sys
from pathlib import Path
from benchmarks import protocols
studies, study, ready = sys.argv[1:]
protocols.STUDIES = Path(studies)
protocols.rows = lambda methods: [("CAI", "gaussian", "thesis")]
protocols.study_command = lambda row, task, logs: [
    sys.executable, study, str(protocols.study_journal(row, task)), protocols.study_name(row, task), ready
]
protocols.run_studies("ThesisTracking-v0", ("CAI",), 1, Path("logs"))
""",
    "tune": """
import sys
from pathlib import Path
from benchmarks import tune
studies, study, ready = sys.argv[1:]
tune.STUDIES = Path(studies)
tune.command = lambda algo, task, mode, trials, steps, logs, folder, pruner: [
    sys.executable, study, str(tune.journal(mode, algo, task, folder)), f"{mode}__{algo}__{task}", ready
]
tune.main(["--algos", "cai", "--tasks", "ThesisTracking-v0", "--trials", "2", "--jobs", "1"])
""",
}


@pytest.mark.parametrize("command", sorted(_DRIVERS))
def test_a_study_stopped_by_sigterm_leaves_its_journal_packed_with_its_running_trial_failed(tmp_path, command):
    """SIGTERM to the protocol, or to ``benchmarks.tune``, while a study runs a trial: the study's process is
    stopped, the trial it was running is marked failed, and the journal's gzipped copy holds that, ready to
    commit."""
    import optuna

    from benchmarks.tune import journal_storage, unpack

    (tmp_path / "study.py").write_text(_HANGING_STUDY)
    (tmp_path / "driver.py").write_text(_DRIVERS[command])
    ready = tmp_path / "ready"
    root = str(Path(protocols.__file__).parents[1])
    env = {**os.environ, "PYTHONPATH": root}
    driver = subprocess.Popen(
        [sys.executable, str(tmp_path / "driver.py"), str(tmp_path / "studies"), str(tmp_path / "study.py"),
         str(ready)], cwd=tmp_path, env=env,
    )  # fmt: skip
    deadline = time.monotonic() + 120
    while not ready.exists() and driver.poll() is None and time.monotonic() < deadline:
        time.sleep(0.2)
    assert ready.exists(), "the study never started its trial"
    study_pid = int(ready.read_text())
    driver.send_signal(signal.SIGTERM)  # to the driver alone, not to its study
    assert driver.wait(timeout=60) == 128 + signal.SIGTERM
    with pytest.raises(ProcessLookupError):  # the study's process went with it
        for _ in range(50):
            os.kill(study_pid, 0)
            time.sleep(0.1)
    (path,) = (tmp_path / "studies").glob("*/*.log") if command == "tune" else (tmp_path / "studies").glob("*.log")
    path.unlink()  # only the packed copy is what a commit keeps
    unpack(path)
    (summary,) = optuna.get_all_study_summaries(journal_storage(path))
    trials = optuna.load_study(study_name=summary.study_name, storage=journal_storage(path)).trials
    assert [trial.state.name for trial in trials] == ["FAIL"]


def test_the_report_shows_each_rows_choice_and_a_choice_on_the_grids_edge(tmp_path):
    means = {f"p{i}": -1.0 + 0.1 * i for i in range(8)}
    means["p2"] = None  # diverged
    chosen = {
        TASK: {
            "TD3": {"point": "p7", "values": protocols.grid_points("TD3")["p7"], "tuning_seeds": [100], "means": means},
            "CAI gaussian thesis": {"point": "p1", "values": protocols.grid_points("CAI")["p1"], "means": means},
            "WF gaussian thesis": {"trial": 3, "tuning_score": -0.5, "values": {"gamma": 0.9}, "trials": 8},
        }
    }
    (tmp_path / "chosen.json").write_text(json.dumps(chosen))
    lines = report.choice_section(tmp_path)
    rows = {line.split(" | ")[0]: line for line in lines if line.startswith("| ")}
    # TD3's p7 is its grid's largest learning rate (of four) and largest τ (of two: no edge to speak of).
    assert (
        rows["| TD3"]
        == "| TD3 | p7 | learning_rate 0.003, tau 0.02 | -0.300 | -0.400, -1.000 | 1 | learning_rate largest |"
    )
    assert rows["| CAI gaussian thesis"].endswith("| -0.900 | -0.300, -1.000 | 1 | – |")  # two-point axes only
    assert rows["| WF gaussian thesis"] == "| WF gaussian thesis | 3 | gamma 0.9 | -0.500 | 8 |"
    assert report.choice_section(tmp_path / "none") == []


def test_the_compute_axis_measures_the_chosen_rows_in_one_sitting_and_refuses_a_task_with_rows_missing(
    tmp_path, fake_models, monkeypatch
):
    from benchmarks import compute

    clock, models = fake_models
    models["DDPG"] = FakeModel(clock, 0.004)
    models["CAI gaussian thesis"] = FakeModel(clock, 0.001)
    built = []
    monkeypatch.setattr(compute, "make_model", lambda spec, seed=None: built.append(spec) or models[spec.label])
    chosen = {
        TASK: {
            "CAI gaussian thesis": {"values": protocols.grid_points("CAI")["p3"]},
            "DDPG": {"values": protocols.grid_points("DDPG")["p5"]},
        }
    }
    (tmp_path / "chosen.json").write_text(json.dumps(chosen))
    with pytest.raises(protocols.ConfigError, match=r"rows not chosen yet, \['CAI epsilon_greedy thesis'\]"):
        protocols.run("as-ran", "compute", (TASK,), ("CAI", "DDPG"), tmp_path, 1)
    with pytest.raises(protocols.ConfigError, match="needs its reference, DDPG"):
        protocols.run("as-ran", "compute", (TASK,), ("CAI",), tmp_path, 1)
    assert not built and not (tmp_path / "compute.json").exists()

    chosen[TASK]["CAI epsilon_greedy thesis"] = {"values": protocols.grid_points("CAI")["p1"]}
    (tmp_path / "chosen.json").write_text(json.dumps(chosen))
    models["CAI epsilon_greedy thesis"] = FakeModel(clock, 0.002)
    protocols.run("as-ran", "compute", (TASK,), ("CAI", "DDPG"), tmp_path, 1)
    # One model per chosen row, built with its chosen values on the first evaluation seed.
    assert sorted(spec.label for spec in built) == ["CAI epsilon_greedy thesis", "CAI gaussian thesis", "DDPG"]
    for spec in built:
        assert spec.seed == 0 and spec.hyperparams.items() >= chosen[TASK][spec.label]["values"].items()
    axis = compute.load(tmp_path)[TASK]
    assert axis == {
        "DDPG": pytest.approx(0.004),
        "CAI gaussian thesis": pytest.approx(0.001),
        "CAI epsilon_greedy thesis": pytest.approx(0.002),
    }
