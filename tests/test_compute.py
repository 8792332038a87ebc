"""The compute axis (benchmarks.compute): costs measured in one sitting, and the report's use of them."""

import json

import pytest

from benchmarks import compute, report
from benchmarks.configs import ConfigError, build_grid
from tests.helpers import FakeModel
from tests.test_harness import saved_run, write_runs


def specs_of(labels):
    spec = build_grid("quick", seeds=1, methods=["DDPG"], tasks=["ThesisCartPole-v0"])[0]

    class Named:
        def __init__(self, label):
            self.label, self.seed = label, 0

    return {label: Named(label) for label in labels} | {"DDPG": spec}


def test_each_configuration_costs_its_rounds_median_ratio_to_the_reference(fake_models):
    clock, models = fake_models
    specs = specs_of(["CAI gaussian thesis", "WF gaussian thesis", "IA gaussian thesis"])
    models["DDPG"] = FakeModel(clock, 0.004, learning_starts=100)
    models["CAI gaussian thesis"] = FakeModel(clock, 0.0005)
    # The machine slows down 3 times for WF's second round (call 3) alone: the median of its ratios ignores it.
    models["WF gaussian thesis"] = FakeModel(clock, 0.001, slow_calls=(3,), slowdown=3.0)
    models["IA gaussian thesis"] = FakeModel(clock, 0.002, fail_at_call=3)  # diverges in round 2
    measured = compute.measure_task(specs, steps=10, rounds=3, log=lambda line: None)

    configs = measured["configurations"]
    assert configs["DDPG"]["ratio_to_reference"] == 1.0
    assert configs["DDPG"]["cpu_seconds_per_step"] == pytest.approx(0.004)
    assert configs["CAI gaussian thesis"]["ratio_to_reference"] == pytest.approx(0.125)
    assert configs["CAI gaussian thesis"]["cpu_seconds_per_step"] == pytest.approx(0.0005)
    assert configs["WF gaussian thesis"]["rounds"] == pytest.approx([0.001, 0.003, 0.001])
    assert configs["WF gaussian thesis"]["cpu_seconds_per_step"] == pytest.approx(0.001)
    assert configs["IA gaussian thesis"]["failed"].startswith("FloatingPointError in round 2")
    assert "cpu_seconds_per_step" not in configs["IA gaussian thesis"]
    # Warmed up past the random steps: learning_starts + 200.
    assert models["DDPG"].warm_up == 300 and models["CAI gaussian thesis"].warm_up == 200
    assert measured["probe_cpu_seconds"] == [0.5, 0.5] and measured["steps"] == 10 and measured["rounds"] == 3


def test_a_slow_moment_of_the_machine_hits_the_reference_of_that_round_too(fake_models):
    clock, models = fake_models
    specs = specs_of(["CAI gaussian thesis"])
    # Rounds 2 and 3 (calls 3 and 4) run 4 times slower for both: the ratios stay 0.25 in every round,
    # and the cost is 0.25 times DDPG's median, 0.016 s a step.
    models["DDPG"] = FakeModel(clock, 0.004, slow_calls=(3, 4), slowdown=4.0)
    models["CAI gaussian thesis"] = FakeModel(clock, 0.001, slow_calls=(3, 4), slowdown=4.0)
    configs = compute.measure_task(specs, steps=10, rounds=3, log=lambda line: None)["configurations"]
    assert configs["CAI gaussian thesis"]["ratio_to_reference"] == pytest.approx(0.25)
    assert configs["CAI gaussian thesis"]["cpu_seconds_per_step"] == pytest.approx(0.004)


def test_bad_arguments_are_refused(fake_models):
    clock, models = fake_models
    with pytest.raises(ConfigError, match="reference='DDPG': not among"):
        compute.measure_task({"CAI": None}, steps=10, rounds=1)
    with pytest.raises(ConfigError, match="steps=0, rounds=1: expected both >= 1"):
        compute.measure_task(specs_of([]), steps=0, rounds=1)
    with pytest.raises(SystemExit):
        compute.main(["--results", "x", "--rounds", "0"])


def test_a_measured_task_is_kept_and_failed_configurations_are_left_off(tmp_path, fake_models, capsys):
    clock, models = fake_models
    models["DDPG"] = FakeModel(clock, 0.004)
    compute.main(["--suite", "quick", "--results", str(tmp_path), "--tasks", "ThesisCartPole-v0", "--methods", "DDPG"])
    saved = json.loads((tmp_path / compute.FILE).read_text())
    assert saved["tasks"]["ThesisCartPole-v0"]["configurations"]["DDPG"]["cpu_seconds_per_step"] == pytest.approx(0.004)
    compute.main(["--suite", "quick", "--results", str(tmp_path), "--tasks", "ThesisCartPole-v0", "--methods", "DDPG"])
    assert "already measured" in capsys.readouterr().out
    saved["tasks"]["ThesisCartPole-v0"]["configurations"]["WF gaussian thesis"] = {"failed": "x", "rounds": []}
    (tmp_path / compute.FILE).write_text(json.dumps(saved))
    assert compute.load(tmp_path) == {"ThesisCartPole-v0": {"DDPG": pytest.approx(0.004)}}


def test_the_report_puts_evaluations_on_the_compute_axis(tmp_path):
    # Levels: seed 0 reaches 500 at step 10, seed 1 at step 20; DDPG's seed 0 at 20 only.
    curve_a, curve_b = (
        [[0, 0.0, 0.0], [10, 600.0, 1.0], [20, 1000.0, 2.0]],
        [[0, 0.0, 0.0], [10, 100.0, 3.0], [20, 900.0, 6.0]],
    )
    runs = [
        dict(saved_run("CAI gaussian thesis", 0, 1000.0, curve_a), train_cpu_seconds=2.0),
        dict(saved_run("CAI gaussian thesis", 1, 900.0, curve_b), train_cpu_seconds=6.0),
        dict(saved_run("DDPG", 0, 600.0, [[0, 0.0, 0.0], [10, 100.0, 0.5], [20, 600.0, 1.0]]), train_cpu_seconds=1.0),
    ]
    axis = {"CAI gaussian thesis": 0.1, "DDPG": 1.0}
    summary = report.summarize_method(runs[:2], 500.0, axis["CAI gaussian thesis"])
    # Median steps to the level 15, times 0.1 s a step; measured over the axis: 2 / (20 * 0.1) and 6 / 2, median 2.
    assert summary["axis_to_level"] == pytest.approx(1.5)
    assert summary["cpu_to_level"] == pytest.approx(3.5)  # the runs' own: 1.0 and 6.0
    assert summary["measured_over_model"] == pytest.approx(2.0)
    assert report.summarize_method(runs[:2], 500.0)["axis_to_level"] is None

    write_runs(tmp_path, runs)
    (tmp_path / compute.FILE).write_text(
        json.dumps(
            {
                "tasks": {
                    "ThesisCartPole-v0": {
                        "date": "2026-12-18 00:00 UTC",
                        "probe_cpu_seconds": [0.1, 0.3],
                        "configurations": {
                            label: {"cpu_seconds_per_step": cost, "ratio_to_reference": cost}
                            for label, cost in axis.items()
                        },
                    }
                }
            }
        )
    )
    text = report.build_report(tmp_path, figures=False)
    assert "ThesisCartPole-v0 2026-12-18 00:00 UTC, probe 0.200 s" in text
    # Areas (trapezoids over 20 steps): 550 and 275 for CAI, 200 for DDPG.
    assert "| CAI gaussian thesis | 412.500 ± 194.454 | 2/2 | 15 | 1.5 | 3.5 |" in text
    assert "| DDPG | 200.000 ± 0.000 | 1/1 | 20 | 20.0 | 1.0 |" in text
    # In steps CAI is first (15); in CPU-seconds on the axis too (1.5 against 20), where the runs' own say DDPG (1.0).
    assert (
        "First to the level: in steps, **CAI gaussian thesis** (15); in CPU-seconds, **CAI gaussian thesis** (1.5)."
        in text
    )
    assert "| CAI gaussian thesis | 10 | 10.00 |" in text  # 1 / 0.1 steps per CPU-second, ten times DDPG's
    assert "| 2.00 |" in text and "| 0.05 |" in text  # measured ÷ axis: CAI 2.0, DDPG 1.0 / (20 * 1.0)

    # Measured ÷ axis: CAI 2.0 and DDPG 0.05, 40 times apart: the slowdown was not alike.
    assert "range from 0.05 (DDPG on ThesisCartPole-v0) to 2.00 (CAI gaussian thesis on ThesisCartPole-v0)" in text
    assert "more than 1.5 times apart" in text
    runs[2]["train_cpu_seconds"] = 40.0  # DDPG's ratio 2.0 now, as CAI's: the runs agree with the axis
    assert "more than 1.5 times apart" not in report.compute_paragraph(
        compute.read(tmp_path), ["ThesisCartPole-v0"], runs
    )
    report.build_report(tmp_path, figures=True)  # the lower row on the axis
    assert (tmp_path / "figures" / "ThesisCartPole-v0.png").stat().st_size > 1000

    (tmp_path / compute.FILE).unlink()
    assert "in CPU-seconds, **DDPG** (1.0)" in report.build_report(tmp_path, figures=False)


def test_the_report_names_the_command_that_measures_its_folders_axis():
    runs = [saved_run("CAI gaussian thesis", 0, 500.0, [[20, 500.0]])]
    empty = {"tasks": {}}
    assert "`python -m benchmarks.compute --results RESULTS`" in report.compute_paragraph(empty, ["x"], runs)
    for run in runs:  # a protocol's run: scored on held-out episodes, from the protocol's own file
        run.update(eval_seed=20000, config_file="benchmarks/hyperparams/as-ran/thesis/cai.yml")
    assert "`python -m benchmarks.protocols as-ran --stage compute`" in report.compute_paragraph(empty, ["x"], runs)
