"""The fair benchmark's protocols: the grid on tuning seeds and tuning episodes, the choice, and the
evaluation on seeds 0-9 and held-out episodes."""

import json
import shutil

import pytest

from benchmarks import protocols
from benchmarks.configs import HELD_OUT_EPISODES, THESIS_METHODS, TUNING_EPISODES
from benchmarks.records import load_runs, save_run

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
