"""The learning benchmark: runs record curves and scores, resume and refuse bad keys; the reference scores."""

import json
import sys

import numpy as np
import pytest

from benchmarks import learning
from benchmarks.scoring import evaluate, reference_policies


def test_run_one_records_a_learning_curve():
    record = learning.run_one("CAI", "ThesisTracking-v0", seed=0, steps=300, eval_episodes=1)
    assert record["steps"] == 300 and record["curve"][-1][0] == 300
    assert len(record["curve"]) == 10
    assert -10 < record["final_score"] < 0


def test_learning_curves_carry_the_training_cpu_seconds_without_the_evaluations(monkeypatch):
    import time

    from benchmarks import scoring

    def slow_evaluate(*args, **kwargs):  # half a CPU-second of evaluation work each time
        until = time.process_time() + 0.5
        while time.process_time() < until:
            pass
        return np.zeros(1)

    monkeypatch.setattr(scoring, "evaluate", slow_evaluate)
    record = learning.run_one("CAI", "ThesisTracking-v0", seed=0, steps=500, eval_episodes=1)
    cpu = [point[2] for point in record["curve"]]
    assert len(cpu) == 10 and cpu[0] > 0 and all(b >= a for a, b in zip(cpu, cpu[1:], strict=False))
    # Nine evaluations (4.5 CPU-seconds) happened before the last point: none of it is counted.
    assert cpu[-1] < 2.0


def test_cart_pole_training_reward_is_the_files_and_the_score_balanced_steps():
    model = learning.build_model("ADHDP-delayed", "ThesisCartPole-v0", 0)
    assert model.get_env().envs[0].unwrapped.reward_mode == "survival"  # the shipped file's env_kwargs
    overrides = {"env_kwargs": {"reward_mode": "failure"}}
    record = learning.run_one("ADHDP-delayed", "ThesisCartPole-v0", 0, 200, 1, overrides=overrides)
    assert record["overrides"] == overrides and record["settings"]["env_kwargs"] == {"reward_mode": "failure"}
    assert 0 <= record["final_score"] <= 1000
    assert record["solved"] == (record["final_score"] >= 1000)


def test_reward_scale_is_the_algorithms_and_a_wrapper_still_works():
    from sb3_contcontrol.envs import ScaleReward

    model = learning.build_model("CAI", "ThesisCartPole-v0", 0, {"reward_scale": 100})
    assert model.reward_scale == 100.0
    wrapper = {"env_wrapper": [{"sb3_contcontrol.envs.ScaleReward": {"scale": 10}}]}
    wrapped = learning.build_model("CAI", "ThesisCartPole-v0", 0, wrapper).get_env().envs[0]
    while not isinstance(wrapped, ScaleReward):
        wrapped = wrapped.env
    assert wrapped.scale == 10.0
    record = learning.run_one("CAI", "ThesisCartPole-v0", 0, 200, 1, overrides={"reward_scale": 100})
    assert record["settings"]["reward_scale"] == 100
    assert 0 <= record["final_score"] <= 1000  # still scored in balanced steps on the unwrapped task


def test_learning_main_skips_finished_runs(tmp_path, monkeypatch, capsys):
    out = tmp_path / "runs.jsonl"
    argv = ["learning", "--methods", "CAI", "--tasks", "ThesisTracking-v0", "--seeds", "2", "--steps", "200"]
    argv += ["--eval-episodes", "1", "--jobs", "1", "--out", str(out)]
    monkeypatch.setattr(sys, "argv", argv)
    learning.main()
    assert len(out.read_text().splitlines()) == 2
    learning.main()
    assert "0 runs to do (2 already" in capsys.readouterr().out
    assert len(out.read_text().splitlines()) == 2
    assert {json.loads(line)["seed"] for line in out.read_text().splitlines()} == {0, 1}


def test_the_thread_count_is_part_of_a_runs_identity(tmp_path, monkeypatch):
    """A run with torch's own thread count is recorded as such and is not taken for the one-thread run."""
    import torch as th

    out = tmp_path / "runs.jsonl"
    base = ["learning", "--methods", "CAI", "--tasks", "ThesisTracking-v0", "--seeds", "1", "--steps", "100"]
    base += ["--eval-episodes", "1", "--jobs", "1", "--out", str(out)]
    default_threads = th.get_num_threads()
    for threads in ("2", "1"):
        monkeypatch.setattr(sys, "argv", [*base, "--threads", threads])
        learning.main()
    first, second = (json.loads(line) for line in out.read_text().splitlines())
    assert first["threads"] == 2 and "threads" not in second
    assert learning.key(first) != learning.key(second)
    th.set_num_threads(default_threads)


def test_learning_main_refuses_a_bad_key_before_any_run(tmp_path, monkeypatch, capsys):
    out = tmp_path / "runs.jsonl"
    argv = ["learning", "--methods", "CAI", "--tasks", "ThesisTracking-v0", "--set", "gamma=3", "--out", str(out)]
    monkeypatch.setattr(sys, "argv", argv)
    with pytest.raises(SystemExit) as exit_:
        learning.main()
    assert exit_.value.code == 2 and "gamma" in capsys.readouterr().err and not out.exists()


def test_reference_scores_are_those_of_the_controllers():
    greedy = reference_policies("ThesisTracking-v0")["greedy pursuit"]
    assert evaluate(greedy, "ThesisTracking-v0", n_episodes=2).mean() > -0.5


@pytest.mark.parametrize("method", ["WF", "IA", "IA-delayed"])
def test_new_methods_run_in_the_learning_benchmark(method):
    policy_kwargs = (
        "dict(net_arch=[64], n_wires=4)" if method == "WF" else "dict(net_arch=[64], interpolation_points=5)"
    )
    overrides = {"policy_kwargs": policy_kwargs}
    record = learning.run_one(method, "ThesisTracking-v0", seed=0, steps=200, eval_episodes=1, overrides=overrides)
    assert record["failed"] is None and len(record["curve"]) == 10
    model = learning.build_model(method, "ThesisTracking-v0", 0, overrides)
    if method == "WF":
        assert model.q_net.n_wires == 4
    else:
        assert model.actor.interpolation_points == 5
        assert (model.actor_update_schedule(1.0) < 1.0) == (method == "IA-delayed")


@pytest.mark.parametrize("error", ["ValueError", "DivergenceError"])
def test_a_diverging_run_is_recorded_as_failed(monkeypatch, error):
    """What the env raised on a NaN action before the learners checked, and what they raise now."""
    from sb3_contcontrol import CAI, DivergenceError

    def diverge(self, *args, **kwargs):
        raise {"ValueError": ValueError, "DivergenceError": DivergenceError}[error]("action contains NaN or inf: [nan]")

    monkeypatch.setattr(CAI, "learn", diverge)
    record = learning.run_one("CAI", "ThesisTracking-v0", seed=0, steps=200, eval_episodes=1)
    assert "diverged" in record["failed"] and "NaN" in record["failed"]
    assert record["final_scores"] == [] and record["final_score"] != record["final_score"]  # NaN
    assert "1 diverged" in learning.summarize([record])


def test_the_summary_keeps_tuning_and_evaluation_seeds_apart():
    """Runs of the same settings on tuning seeds (100 and up) and on evaluation seeds are two rows, each with
    its seeds; a row never averages over both."""

    def record(seed, score):
        identity = {"task": "ThesisCartPole-v0", "method": "WF", "mode": "thesis", "overrides": {}, "steps": 100}
        return {
            **identity,
            "seed": seed,
            "failed": None,
            "final_score": score,
            "curve": [(100, score)],
            "solved": False,
        }

    table = learning.summarize([record(0, 10.0), record(1, 20.0), record(100, 500.0)])
    rows = [line for line in table.splitlines() if line.startswith("| ThesisCartPole-v0")]
    assert len(rows) == 2
    assert "| 2 (0-1) | 15.000 ± 5.000 |" in rows[0] and "| 1 (100-100) | 500.000 ± 0.000 |" in rows[1]


def test_key_json_options_parse_or_name_the_option(capsys):
    import argparse

    assert learning.assignment('improve_toward="sampled"') == ("improve_toward", "sampled")
    kwargs = "dict(net_arch=[64, 64])"
    assert learning.assignment(f'policy_kwargs="{kwargs}"') == ("policy_kwargs", kwargs)
    assert learning.assignment("gamma=0.9") == ("gamma", 0.9)
    parser = argparse.ArgumentParser(prog="learning")
    learning.add_diagnosis_arguments(parser)
    assert parser.parse_args(["--set", "gamma=0.9", "n_envs=4"]).set == [("gamma", 0.9), ("n_envs", 4)]
    for bad, said in (("gamma", "is not NAME=JSON"), ("improve_toward=sampled", "a string is quoted twice")):
        with pytest.raises(SystemExit):
            parser.parse_args(["--set", bad])
        error = capsys.readouterr().err
        assert "argument --set" in error and said in error, error


def test_runs_file_survives_a_last_record_cut_short(tmp_path, capsys):
    out = tmp_path / "runs.jsonl"
    learning.append(out, {"seed": 0})
    with out.open("a") as stream:
        stream.write('{"seed": 1, "final')  # the machine stopped in the middle of a write
    assert learning.load(out) == [{"seed": 0}]
    assert "line 2: an unfinished last record" in capsys.readouterr().out
    learning.append(out, {"seed": 1})  # the command started again runs seed 1 again
    assert learning.load(out) == [{"seed": 0}, {"seed": 1}]
    out.write_text('{"seed": 0}\n{"seed": 1, "fin\n{"seed": 2}\n')
    with pytest.raises(ValueError, match="line 2: not a JSON record"):
        learning.load(out)
