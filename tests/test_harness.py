"""The benchmark harness: a tiny grid end to end, the report's numbers, resuming, Ray, bad configs."""

import json
import os
import shutil
from pathlib import Path

import pytest

from benchmarks import configs, harness, records, report
from benchmarks.configs import ConfigError, build_grid

ROOT = Path(__file__).resolve().parents[1]
TINY = {"suite_name": "quick", "seeds": 2, "methods": ["CAI", "DDPG"], "tasks": ["ThesisTracking-v0"], "steps": 300}


def test_tiny_grid_end_to_end(tmp_path):
    specs = build_grid(**TINY)
    assert [spec.label for spec in specs] == ["CAI gaussian thesis"] * 2 + ["DDPG"] * 2
    harness.run_grid(specs, tmp_path, jobs=2, progress=False)

    runs = records.load_runs(tmp_path)
    assert [run["run_id"] for run in runs] == [
        "ThesisTracking-v0/CAI__gaussian__thesis__seed0",
        "ThesisTracking-v0/CAI__gaussian__thesis__seed1",
        "ThesisTracking-v0/DDPG__seed0",
        "ThesisTracking-v0/DDPG__seed1",
    ]
    assert sorted(p.name for p in tmp_path.iterdir() if p.is_file() and not p.name.startswith(".")) == [
        "references.json",
        "runs.jsonl",
    ]
    record = runs[0]
    assert record["failed"] is None and record["steps"] == 300 and len(record["curve"]) == 5
    assert record["steps_per_second"] > 0 and record["train_seconds"] <= record["seconds"]
    assert [len(point) for point in record["curve"]] == [3] * 5  # steps, score, training CPU-seconds
    assert record["curve"][-1][2] == record["train_cpu_seconds"] > 0
    assert len(record["probe_cpu_seconds"]) == 2 and min(record["probe_cpu_seconds"]) > 0  # before, after
    assert (tmp_path / "tensorboard" / "ThesisTracking-v0" / "CAI__gaussian__thesis__seed0_1").is_dir()
    references = json.loads((tmp_path / "references.json").read_text())
    assert set(references["ThesisTracking-v0"]) == {"random", "greedy pursuit"}

    path = report.write_report(tmp_path)
    text = path.read_text()
    for heading in ("### Final results", "### Speed of learning", "### Throughput", "### What it shows"):
        assert heading in text
    assert "| DDPG |" in text and "| 1.00 |" in text  # DDPG's ratio to itself
    assert "Machine speed (`benchmarks.scoring.speed_probe`" in text and "over 4 runs." in text
    assert (tmp_path / "figures" / "ThesisTracking-v0.png").stat().st_size > 1000


def saved_run(label, seed, final, curve, task="ThesisCartPole-v0", failed=None, speed=100.0):
    return {
        "run_id": f"{task}/{label}__seed{seed}",
        "label": label,
        "method": label.split()[0],
        "task": task,
        "seed": seed,
        "steps": 20,
        "sitting": "s1",
        "failed": failed,
        "final_score": final,
        "final_scores": [] if failed else [final],
        "solved": final is not None and final >= 1000,
        "curve": curve,
        "steps_per_second": speed,
    }


def write_runs(folder, runs):
    for run in runs:
        records.save_run(folder, run)


def test_report_numbers_from_fixed_runs(tmp_path):
    write_runs(
        tmp_path,
        [
            saved_run("CAI gaussian thesis", 0, 1000.0, [[0, 0.0], [10, 1000.0], [20, 1000.0]], speed=300.0),
            saved_run("CAI gaussian thesis", 1, 400.0, [[0, 0.0], [10, 200.0], [20, 400.0]], speed=200.0),
            saved_run("CAI gaussian thesis", 2, 700.0, [[0, 100.0], [10, 500.0], [20, 700.0]], speed=400.0),
            saved_run("DDPG", 0, 100.0, [[0, 0.0], [10, 50.0], [20, 100.0]], speed=100.0),
            saved_run("DDPG", 1, None, [[0, 0.0]], failed="FloatingPointError at step 5: nan", speed=None),
        ],
    )
    (tmp_path / "references.json").write_text(json.dumps({"ThesisCartPole-v0": {"random": 31.6}}))
    text = report.build_report(tmp_path, figures=False)

    # By hand: final scores 1000, 400, 700: mean 700, sample std 300; 1 of 3 solved.
    assert "| CAI gaussian thesis | 3 | 700.000 | 300.000 |" in text
    assert "| 1/3 | 0 |" in text
    # rliable's percentile interval of the mean of 3 seeds: each extreme has 1/27 > 2.5% of the resamples.
    assert "| 700.000 | 300.000 | [400.000, 1000.000] | 700.000 [400.000, 1000.000] |" in text
    # Areas: (500*10 + 1000*10)/20 = 750, (100*10 + 300*10)/20 = 200, (300*10 + 600*10)/20 = 450: mean 466.667.
    assert report.curve_area([[0, 0.0], [10, 1000.0], [20, 1000.0]]) == 750.0
    assert "| CAI gaussian thesis | 466.667 ± 275.379 |" in text
    # Level 500: seed 0 at step 10, seed 2 at step 10 (500 >= 500), seed 1 never.
    assert "| 2/3 | 10 |" in text
    # DDPG: one diverged run, counted and left out.
    assert "| DDPG | 2 | 100.000 | 0.000 | [100.000, 100.000] | 100.000 [100.000, 100.000] | 0/2 | 1 |" in text
    assert "1 diverged" in text
    # Throughput: medians 300 and 100, ratio 3.00.
    assert "| CAI gaussian thesis | 300 | 3.00 |" in text
    assert "random 31.600" in text
    assert "The thesis's headline holds here" in text


def test_the_report_says_when_runs_were_made_at_different_machine_speeds(tmp_path):
    curve = [[0, 0.0, 0.0], [20, 100.0, 1.0]]
    runs = [
        dict(saved_run("CAI gaussian thesis", 0, 100.0, curve), probe_cpu_seconds=[0.1, 0.1]),
        dict(saved_run("CAI gaussian thesis", 1, 100.0, curve), probe_cpu_seconds=[0.2, 0.4]),
        dict(saved_run("DDPG", 0, 100.0, curve), probe_cpu_seconds=[0.1, 0.12]),
        saved_run("DDPG", 1, 100.0, curve),  # made before the probe
    ]
    text = report.machine_speed(runs)
    # Run means 0.1, 0.3, 0.11: median 0.11, the slowest 3.0 times the fastest; one run without.
    assert "median 0.110 s, from 0.100 to 0.300 over 3 runs; 1 runs were made before the probe." in text
    assert "3.0 times slower than the fastest's" in text
    assert "times slower" not in report.machine_speed(runs[2:] + runs[:1])  # 0.1 and 0.11 agree
    assert "no run recorded" in report.machine_speed(runs[3:])

    write_runs(tmp_path, runs)
    table = report.build_report(tmp_path, figures=False)
    assert "| CAI gaussian thesis | 100 | 1.00 | 0.200 |" in table  # the median of 0.1 and 0.3
    assert "| DDPG | 100 | 1.00 | 0.110 |" in table  # one run with the probe


def test_the_harness_refuses_a_machine_much_slower_than_the_saved_runs(tmp_path):
    assert harness.check_machine_speed(tmp_path, 1.5) is None  # no saved runs: nothing to compare
    write_runs(tmp_path, [saved_run("DDPG", 0, 1.0, [[0, 0.0]])])
    assert harness.check_machine_speed(tmp_path, 1.5) is None  # saved runs without a probe
    write_runs(tmp_path, [dict(saved_run("DDPG", 1, 1.0, [[0, 0.0]]), probe_cpu_seconds=[1e-6, 1e-6])])
    with pytest.raises(ConfigError, match="times slower than when the 1 saved runs.*--max-slowdown 0"):
        harness.check_machine_speed(tmp_path, 1.5)  # no machine makes 200 updates in a microsecond
    harness.check_machine_speed(tmp_path, 0)  # the check turned off
    write_runs(tmp_path, [dict(saved_run("DDPG", 1, 1.0, [[0, 0.0]]), probe_cpu_seconds=[100.0, 100.0])])
    harness.check_machine_speed(tmp_path, 1.5)  # a slower machine then: fine
    with pytest.raises(ConfigError, match="max_slowdown=0.5: expected a ratio >= 1, or 0"):
        harness.check_machine_speed(tmp_path, 0.5)


def test_the_command_line_refuses_a_slowdown_below_one(capsys):
    with pytest.raises(SystemExit) as exit_info:
        harness.main(["--suite", "quick", "--max-slowdown", "0.3"])
    assert exit_info.value.code == 2
    assert "--max-slowdown: '0.3': expected a ratio >= 1, or 0 for no check" in capsys.readouterr().err


def test_speed_probe_refuses_no_work():
    from benchmarks.scoring import speed_probe

    with pytest.raises(ValueError, match="iterations and repeats must be >= 1"):
        speed_probe(iterations=0)


def test_interrupted_grid_resumes_without_redoing_finished_runs(tmp_path, monkeypatch):
    specs = build_grid(**{**TINY, "methods": ["CAI"], "seeds": 3, "steps": 200})
    real = harness.execute_run
    calls = []

    def interrupted(spec, results, sitting):
        calls.append(spec.run_id)
        if len(calls) == 2:
            raise KeyboardInterrupt  # the harness is killed during the second run
        return real(spec, results, sitting)

    monkeypatch.setattr(harness, "execute_run", interrupted)
    with pytest.raises(KeyboardInterrupt):
        harness.run_grid(specs, tmp_path, jobs=1, progress=False)
    assert [run["seed"] for run in records.load_runs(tmp_path)] == [0]
    assert not list(tmp_path.glob("*.tmp")) and not list(tmp_path.glob(".*.tmp"))  # no partial files
    first = records.load_runs(tmp_path)[0]

    calls.clear()
    monkeypatch.setattr(
        harness, "execute_run", lambda spec, results, sitting: calls.append(spec.run_id) or real(spec, results, sitting)
    )
    ran = harness.run_grid(specs, tmp_path, jobs=1, progress=False)
    assert [spec.seed for spec in ran] == [1, 2] and len(calls) == 2
    assert records.load_runs(tmp_path)[0] == first
    assert harness.run_grid(specs, tmp_path, jobs=1, progress=False) == []


def test_a_changed_configuration_is_run_again(tmp_path):
    (spec,) = build_grid(**{**TINY, "methods": ["CAI"], "seeds": 1, "steps": 200})
    harness.run_grid([spec], tmp_path, jobs=1, progress=False)
    assert harness.finished(records.by_id(tmp_path), spec)
    (longer,) = build_grid(**{**TINY, "methods": ["CAI"], "seeds": 1, "steps": 250})
    assert not harness.finished(records.by_id(tmp_path), longer)


@pytest.mark.parametrize(
    ("owner", "name", "value"),
    [("CAI", "variance_rate", 0.01), ("ThesisOffPolicyAlgorithm", "exploration_center", "raw")],
)
def test_a_changed_constructor_default_makes_the_saved_runs_stale(tmp_path, monkeypatch, owner, name, value):
    """A default of the method's class or of a base class that the run's entry leaves to it: its saved runs are
    stale once it changes; while the defaults are the frozen ones, a run keeps the fingerprint it had before
    defaults were covered."""
    import hashlib
    from dataclasses import asdict

    spec = _saved_run_with_frozen_defaults(tmp_path, monkeypatch)
    before = {k: v for k, v in asdict(spec).items() if k not in ("eval_seed", "final_episodes", "point")}
    plain = hashlib.sha256(json.dumps(before, sort_keys=True, default=str).encode()).hexdigest()[:16]
    assert spec.fingerprint() == plain and harness.finished(records.by_id(tmp_path), spec)

    assert name not in spec.overrides()
    _change_default(monkeypatch, owner, name, value)
    try:
        assert configs.changed_defaults("CAI") == {f"algorithm.{name}": repr(value)}
        assert not harness.finished(records.by_id(tmp_path), spec)
    finally:
        monkeypatch.undo()
        configs.changed_defaults.cache_clear()


def _saved_run_with_frozen_defaults(tmp_path, monkeypatch):
    """A thesis-mode CAI run, saved, with the frozen defaults taken to be CAI's present ones."""
    frozen = tmp_path / "frozen.json"
    frozen.write_text(json.dumps({"CAI": configs.constructor_defaults("CAI")}))
    monkeypatch.setattr(configs, "FROZEN_DEFAULTS", frozen)
    configs.changed_defaults.cache_clear()
    (spec,) = build_grid(**{**TINY, "methods": ["CAI"], "seeds": 1, "steps": 200})
    harness.run_grid([spec], tmp_path, jobs=1, progress=False)
    return spec


def _change_default(monkeypatch, owner, name, value):
    import inspect

    from sb3_contcontrol import CAI
    from sb3_contcontrol.common.off_policy import ThesisOffPolicyAlgorithm

    init = {"CAI": CAI, "ThesisOffPolicyAlgorithm": ThesisOffPolicyAlgorithm}[owner].__init__
    names = [p.name for p in inspect.signature(init).parameters.values() if p.default is not inspect.Parameter.empty]
    defaults = list(init.__defaults__)
    defaults[names.index(name)] = value
    monkeypatch.setattr(init, "__defaults__", tuple(defaults))
    configs.changed_defaults.cache_clear()


@pytest.mark.parametrize(
    ("owner", "name", "value"),
    [
        ("CAI", "improve_toward", "sampled"),  # the entry sets it (sampled); the default is executed
        ("ThesisOffPolicyAlgorithm", "exploration_std", 0.2),  # the entry sets it
        ("ThesisOffPolicyAlgorithm", "exploration", "epsilon_greedy"),  # the grid's exploration sets it
        ("CAI", "n_steps", 1),  # None and 1 both come to 1 in thesis mode
    ],
)
def test_a_changed_default_that_does_not_reach_the_run_leaves_it_finished(tmp_path, monkeypatch, owner, name, value):
    """A default the run sets itself, or an n_steps default that comes to the same value in the run's mode, does
    not shape the run: its saved run stays finished. In replay mode, where None is 3, the n_steps change reaches
    a run that leaves n_steps to the default."""
    spec = _saved_run_with_frozen_defaults(tmp_path, monkeypatch)
    _change_default(monkeypatch, owner, name, value)
    try:
        assert configs.changed_defaults("CAI") == {f"algorithm.{name}": repr(value)}
        assert harness.finished(records.by_id(tmp_path), spec)
        replay = configs.reaching_defaults("CAI", {"online": False})
        assert ("algorithm.n_steps" in replay) == (name == "n_steps")
    finally:
        monkeypatch.undo()
        configs.changed_defaults.cache_clear()


def test_a_keyword_added_with_its_listed_inert_default_leaves_the_saved_runs_finished(tmp_path, monkeypatch):
    """A keyword that was not there when the defaults were frozen (here exploration_center, which the run
    leaves to its default, taken out of the frozen set) reaches the run, unless INERT_NEW_DEFAULTS lists it
    with its present default; listed with another default, it reaches the run again."""
    spec = _saved_run_with_frozen_defaults(tmp_path, monkeypatch)
    frozen = json.loads(configs.FROZEN_DEFAULTS.read_text())
    name = "algorithm.exploration_center"
    assert "exploration_center" not in spec.overrides()
    present = frozen["CAI"].pop(name)
    configs.FROZEN_DEFAULTS.write_text(json.dumps(frozen))
    try:
        for inert, stale in (({}, True), ({"CAI": {name: present}}, False), ({"CAI": {name: "0.5"}}, True)):
            monkeypatch.setattr(configs, "INERT_NEW_DEFAULTS", inert)
            configs.changed_defaults.cache_clear()
            assert (name in configs.changed_defaults("CAI")) is stale
            assert harness.finished(records.by_id(tmp_path), spec) is not stale
    finally:
        configs.changed_defaults.cache_clear()


def test_the_shipped_files_runs_keep_their_fingerprints_after_td_error_clip():
    """WireFitting's td_error_clip came after the freeze with the default None (no clip): no run is stale for it."""
    assert "algorithm.td_error_clip" not in configs.frozen_defaults("WF")
    assert "algorithm.td_error_clip" not in configs.changed_defaults("WF")


@pytest.mark.parametrize("suite", ["quick", "thesis"])
def test_the_committed_suite_runs_are_the_runs_the_shipped_files_make(suite):
    """benchmarks/results/SUITE holds, for every run of the suite as the shipped files give it now, a run of
    that configuration and nothing else: an entry changed without its runs made again would leave the
    committed report (and the README's headline, made from it) with numbers the shipped files do not make."""
    specs = build_grid(suite)
    recorded = records.by_id(ROOT / "benchmarks" / "results" / suite)
    stale = [spec.run_id for spec in specs if not harness.finished(recorded, spec)]
    command = f"python -m benchmarks.harness --suite {suite} --results benchmarks/results/{suite}"
    assert not stale, f"{len(stale)} runs made from other settings than the shipped ones ({command} redoes them)"
    assert set(recorded) == {spec.run_id for spec in specs}


def test_env_wrapper_with_keywords_wraps_the_training_env():
    from dataclasses import replace

    from sb3_contcontrol.envs import ScaleReward

    (spec,) = build_grid(**{**TINY, "methods": ["CAI"], "seeds": 1, "tasks": ["ThesisCartPole-v0"]})
    hyperparams = {**spec.hyperparams, "env_wrapper": [{"sb3_contcontrol.envs.ScaleReward": {"scale": 100}}]}
    model = harness.make_model(replace(spec, hyperparams=hyperparams))
    wrapped = model.get_env().envs[0]
    while not isinstance(wrapped, ScaleReward):
        wrapped = wrapped.env
    assert wrapped.scale == 100.0


def test_a_diverging_run_is_recorded_and_the_grid_goes_on(tmp_path, monkeypatch):
    from sb3_contcontrol import CAI

    def diverge(self, *args, **kwargs):
        raise ValueError("action contains NaN or inf: [nan nan]")

    monkeypatch.setattr(CAI, "learn", diverge)
    specs = build_grid(**{**TINY, "seeds": 1, "steps": 200})
    harness.run_grid(specs, tmp_path, jobs=1, progress=False)
    cai, ddpg = records.load_runs(tmp_path)
    assert "NaN" in cai["failed"] and cai["final_score"] is None
    assert ddpg["failed"] is None
    assert "| CAI gaussian thesis | 1 | – | – | – | – | 1 |" in report.build_report(tmp_path, figures=False)


def test_ray_backend_runs_the_tiny_grid(tmp_path):
    pytest.importorskip("ray")
    specs = build_grid(**{**TINY, "methods": ["CAI"], "steps": 200})
    harness.run_grid(specs, tmp_path, jobs=2, backend="ray", progress=False)
    runs = records.load_runs(tmp_path)
    assert sorted(r["seed"] for r in runs) == [0, 1]
    assert all(r["failed"] is None and r["curve"] for r in runs)


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"suite_name": "huge"}, ["suite", "huge", "quick"]),
        ({"suite_name": "quick", "methods": ["SAC"]}, ["method", "SAC"]),
        ({"suite_name": "quick", "tasks": ["Pendulum-v1"]}, ["task", "Pendulum-v1"]),
        ({"suite_name": "quick", "seeds": 0}, ["seeds"]),
        ({"suite_name": "quick", "modes": ["offline"]}, ["mode", "offline", "thesis"]),
    ],
)
def test_unknown_names_are_refused(kwargs, words):
    with pytest.raises(ConfigError) as error:
        build_grid(**kwargs)
    assert all(word in str(error.value) for word in words)


@pytest.fixture
def hyperparams(tmp_path, monkeypatch):
    """A copy of the hyperparameter files that a test may break."""
    folder = tmp_path / "hyperparams"
    shutil.copytree(configs.HYPERPARAMS, folder)
    monkeypatch.setattr(configs, "HYPERPARAMS", folder)
    return folder


def test_malformed_yaml_names_the_file(hyperparams):
    (hyperparams / "thesis" / "cai.yml").write_text("ThesisTracking-v0: [unclosed\n")
    with pytest.raises(ConfigError, match=r"thesis/cai\.yml: malformed YAML"):
        build_grid(**TINY)


@pytest.mark.parametrize(
    "line, words",
    [
        ("  gamma: 2.0\n", ["cai.yml", "ThesisTracking-v0", "gamma"]),
        ("  exploration_stdd: 0.1\n", ["cai.yml", "exploration_stdd"]),
        ('  policy_kwargs: "dict(net_arch=[64], activation_fn=nn.Nope)"\n', ["cai.yml", "policy_kwargs", "nn.Nope"]),
        ("  learning_rate: exp_0.1\n", ["cai.yml", "learning_rate"]),
    ],
)
def test_rejected_hyperparameters_fail_before_any_run(hyperparams, tmp_path, line, words, capsys):
    path = hyperparams / "thesis" / "cai.yml"
    head, tail = path.read_text().split("ThesisTracking-v0:\n", 1)
    block, rest = tail.split("\n\n", 1)
    key = line.split(":")[0]
    kept = [entry for entry in block.splitlines() if entry.split(":")[0] != key]  # YAML: a repeated key would win
    path.write_text(head + "ThesisTracking-v0:\n" + line + "\n".join(kept) + "\n\n" + rest)
    results = tmp_path / "results"
    with pytest.raises(SystemExit) as exit_:
        harness.main(
            ["--suite", "quick", "--methods", "CAI", "--tasks", "ThesisTracking-v0", "--results", str(results)]
        )
    assert exit_.value.code == 2
    message = capsys.readouterr().err
    assert all(word in message for word in words), message
    assert not records.runs_file(results).exists()


def test_normalize_wraps_vecnormalize_and_scores_the_raw_task(tmp_path, monkeypatch):
    from dataclasses import replace

    from benchmarks.scoring import evaluate

    (spec,) = build_grid(**{**TINY, "methods": ["CAI"], "seeds": 1})
    hyperparams = {**spec.hyperparams, "normalize": "dict(norm_obs=True, norm_reward=True)"}
    spec = replace(spec, hyperparams=hyperparams)
    model = harness.make_model(spec)
    normalizer = model.get_vec_normalize_env()
    assert normalizer is not None and normalizer.norm_reward and normalizer.norm_obs
    record = harness.execute_run(spec, str(tmp_path), "s")
    assert record["failed"] is None and -12 < record["final_score"] < 0  # mean reward per step, unnormalised
    seen = []
    monkeypatch.setattr(normalizer, "normalize_obs", lambda obs: seen.append(obs) or obs)
    evaluate(model, spec.task, n_episodes=1)
    assert len(seen) == 300  # every observation of the episode went through the model's statistics


def test_the_thesis_suite_is_the_comparison_issue_13_names():
    from collections import Counter

    specs = build_grid("thesis")
    rows = Counter((spec.method if spec.mode is None else (spec.mode, spec.exploration)) for spec in specs)
    # The seven variants x both explorations in thesis mode on the three tasks, 10 seeds: 420 runs.
    assert rows[("thesis", "gaussian")] == rows[("thesis", "epsilon_greedy")] == 7 * 3 * 10
    assert rows["DDPG"] == rows["TD3"] == 3 * 10
    # The costly rows, at least 3 seeds: TQC, and replay mode with Gaussian exploration only.
    assert (
        rows["TQC"] == 3 * 3 and rows[("replay", "gaussian")] == 7 * 3 * 3 and ("replay", "epsilon_greedy") not in rows
    )
    assert {spec.steps for spec in specs} == {100_000}
    assert len(build_grid("thesis", seeds=2)) == (7 * 2 + 7 + 3) * 3 * 2  # --seeds: every row alike
    # --modes thesis: the thesis-mode rows first, with the baselines; the costly replay rows later
    narrowed = Counter(spec.mode for spec in build_grid("thesis", modes=["thesis"]))
    assert narrowed == {"thesis": 420, None: rows["DDPG"] + rows["TD3"] + rows["TQC"]}


def test_a_baselines_changed_n_steps_default_reaches_its_runs(monkeypatch):
    """A baseline has no ``online``: a change of its n_steps default (an upgraded SB3) reaches its runs unless the
    entry sets n_steps."""
    monkeypatch.setattr(configs, "changed_defaults", lambda method: {"algorithm.n_steps": "3"})
    monkeypatch.setattr(configs, "frozen_defaults", lambda method: {"algorithm.n_steps": "1"})
    assert configs.reaching_defaults("DDPG", {"learning_rate": 1e-3}) == {"algorithm.n_steps": "3"}
    assert configs.reaching_defaults("DDPG", {"n_steps": 1}) == {}


def test_run_records_are_one_sorted_line_each_and_a_run_again_replaces_its_line(tmp_path):
    records.save_run(tmp_path, {"run_id": "ThesisTracking-v0/DDPG__seed0", "final_score": 1.0})
    records.save_run(tmp_path, {"run_id": "ThesisTracking-v0/CAI__seed0", "final_score": 2.0})
    records.save_run(tmp_path, {"run_id": "ThesisTracking-v0/DDPG__seed0", "final_score": 3.0})
    lines = records.runs_file(tmp_path).read_text().splitlines()
    assert [json.loads(line) for line in lines] == [
        {"run_id": "ThesisTracking-v0/CAI__seed0", "final_score": 2.0},
        {"run_id": "ThesisTracking-v0/DDPG__seed0", "final_score": 3.0},
    ]


def _save_many(folder, first):
    for seed in range(first, first + 40):
        records.save_run(folder, {"run_id": f"ThesisTracking-v0/CAI__seed{seed}"})


def test_two_processes_adding_runs_to_one_folder_keep_all_of_them(tmp_path):
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(2) as pool:
        list(pool.map(_save_many, [tmp_path, tmp_path], [0, 40]))
    assert len(records.load_runs(tmp_path)) == 80


def test_a_folder_of_one_file_a_run_is_packed_into_runs_jsonl(tmp_path):
    """Results folders made when the harness wrote RESULTS/runs/TASK/NAME.json resume and report."""
    old = {"run_id": "ThesisTracking-v0/CAI__seed0", "session": "s1", "final_score": 1.0}
    path = tmp_path / "runs" / "ThesisTracking-v0" / "CAI__seed0.json"
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps(old))
    assert records.load_runs(tmp_path) == [
        {"run_id": "ThesisTracking-v0/CAI__seed0", "sitting": "s1", "final_score": 1.0}
    ]
    assert not (tmp_path / "runs").exists() and records.runs_file(tmp_path).exists()


@pytest.mark.parametrize("umask", [0o022, 0o077])
def test_atomic_writes_give_the_file_the_mode_a_plain_open_would(tmp_path, umask):
    """The file left behind has the mode a plain open() gives under the umask of the moment (not a private
    temporary's 0o600), and no temporary file is left beside it."""
    from benchmarks import atomic

    path = tmp_path / "runs" / "run.json"
    previous = os.umask(umask)
    try:
        atomic.write_json(path, {"seed": 0})
        plain = tmp_path / "plain.json"
        plain.write_text("{}")
    finally:
        os.umask(previous)
    assert json.loads(path.read_text()) == {"seed": 0}
    assert path.stat().st_mode & 0o777 == plain.stat().st_mode & 0o777 == 0o666 & ~umask
    assert [p.name for p in path.parent.iterdir()] == ["run.json"]


def test_a_report_section_is_its_body_to_the_next_heading_of_its_level_without_figures():
    text = "# Report\n\n## A\n\nx\n\n![figure](figures/a.png)\n\n### A1\n\ny\n\n## B\n\nz\n"
    body = report.section(text, "A")
    assert body.startswith("x\n") and "### A1\n\ny" in body
    assert "png" not in body and "z" not in body
    with pytest.raises(ConfigError, match="'C': not in the report; its sections are \\['A', 'B'\\]"):
        report.section(text, "C")
