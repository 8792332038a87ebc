"""The comparison of the two protocols: their headline side by side and the targets against TD3, on runs
whose numbers are known."""

import json

import numpy as np
import pytest

from benchmarks import comparison, records, report, statistics

TASK = "ThesisCartPole-v0"
REFERENCES = {TASK: {"random": 0.0, "linear (LQR)": 1000.0}}


@pytest.fixture(autouse=True)
def few_replications(monkeypatch):
    monkeypatch.setattr(statistics, "REPS", 200)
    monkeypatch.setattr(statistics, "PERMUTATIONS", 500)


def evaluated(label, seed, final, curve, cpu_per_step, failed=None):
    """An evaluation run of 100 steps: ``curve`` as [step, score] pairs, its CPU-seconds at ``cpu_per_step``."""
    return {
        "run_id": f"{TASK}/{label.replace(' ', '__')}__seed{seed}", "label": label, "method": label.split()[0],
        "task": TASK, "seed": seed, "steps": 100, "sitting": "s", "failed": failed, "eval_seed": 20000,
        "final_episodes": 100, "final_score": final, "final_scores": [] if failed else [final], "solved": False,
        "curve": [[step, score, step * cpu_per_step] for step, score in curve],
        "train_cpu_seconds": 100 * cpu_per_step, "steps_per_second": 1.0,
    }  # fmt: skip


def protocol(folder, rows):
    """Save ``rows`` ({label: (final, curve, CPU-seconds per step)}) on seeds 0-9 with the references."""
    for label, (final, curve, cost) in rows.items():
        for seed in range(10):
            records.save_run(folder, evaluated(label, seed, final + seed, curve, cost))
    (folder / "references.json").write_text(json.dumps(REFERENCES))


def test_scores_at_equal_cpu_seconds_take_the_last_evaluation_made_within_them():
    run = evaluated("TD3", 0, 900.0, [[50, 300.0], [100, 900.0]], cpu_per_step=1.0)
    assert comparison.scores_at_cpu([run], 100.0, None) == [900.0]  # the whole run fits: its final score
    assert comparison.scores_at_cpu([run], 99.0, None) == [300.0]
    assert comparison.scores_at_cpu([run], 49.0, None) == [None]  # nothing evaluated that early
    # On a compute axis, the CPU-seconds are the steps times the configuration's cost per step.
    assert comparison.scores_at_cpu([run], 49.0, 0.5) == [300.0]
    diverged = evaluated("TD3", 1, 0.0, [[50, 300.0]], cpu_per_step=1.0, failed="DivergenceError")
    assert comparison.scores_at_cpu([diverged], 1000.0, None) == [None]


def test_both_protocols_side_by_side_with_their_claims_and_the_targets_against_td3(tmp_path):
    # As-ran: CAI ahead of WF; tuned: TD3 ahead on steps, but ten times dearer a step than CAI.
    protocol(tmp_path / "as-ran", {
        "CAI gaussian thesis": (700.0, [[50, 400.0], [100, 700.0]], 0.01),
        "WF gaussian thesis": (200.0, [[50, 100.0], [100, 200.0]], 0.01),
        "TD3": (800.0, [[50, 100.0], [100, 800.0]], 0.1),
    })  # fmt: skip
    protocol(tmp_path / "tuned", {
        "CAI gaussian thesis": (850.0, [[50, 500.0], [100, 850.0]], 0.01),
        "WF gaussian thesis": (300.0, [[50, 100.0], [100, 300.0]], 0.01),
        "TD3": (900.0, [[5, 50.0], [50, 600.0], [100, 900.0]], 0.1),
    })  # fmt: skip
    text = comparison.build(comparison.views_of(tmp_path), figures=tmp_path)

    headline = text.split("## Headline")[1].split("## ")[0]
    assert "| row | as-ran: IQM [interval] (runs) | tuned: IQM [interval] (runs) |" in headline
    # IQM of 850..859: scipy's trimmed mean drops two of ten at each end, seeds 2-7 (0.8545); of 700..709: 0.7045.
    cai = next(line for line in headline.splitlines() if line.startswith("| CAI gaussian thesis |"))
    assert "| 0.705 [" in cai and "(10) | 0.855 [" in cai
    assert headline.index("| TD3 |") < headline.index("| CAI gaussian thesis |")  # tuned's ranking first
    assert "| CAI best of the four | as-ran | 1 | 0 | 0 | 0 |" in headline
    assert "| CAI best of the four | tuned | 1 | 0 | 0 | 0 |" in headline
    assert "held-out episodes" in headline
    assert "| tuned | CAI best of the four | CAI gaussian thesis > WF gaussian thesis |" in text

    targets = {line.split(" | ")[0]: line for line in text.split("## Targets against TD3")[1].splitlines()[1:]}
    tuned = targets["| tuned"]
    # Equal steps: 0.855 against TD3's 0.9045, a ratio of 0.94, within 10%.
    assert "| CAI gaussian thesis | 0.855 [" in tuned and "| 0.94 (−6%) | yes |" in tuned
    # Equal CPU-seconds: CAI's whole run is 1 CPU-second; TD3's last evaluation within it is at step 5 (50).
    assert "| 1 (CAI gaussian thesis's budget) | 0.855 [" in tuned and "| 0.050 [" in tuned and "| yes (+0.80" in tuned
    # What the runs show: none diverged; from 80% of the budget (step 50's 500 and 600) to the end, CAI gained
    # 0.3545 and TD3 0.3045 in the median.
    diverged, late = tuned.split(" | ")[-2:]
    assert diverged == "0/10, 0/10" and [float(x) for x in late.strip(" |").split(", ")] == pytest.approx(
        [0.3545, 0.3045], abs=6e-4
    )
    assert targets["| as-ran"].split(" | ")[5] == "0.88 (−12%)" and "| no |" in targets["| as-ran"]
    for figure in ("protocols.png", "profiles.png"):
        assert (tmp_path / "figures" / figure).stat().st_size > 1000


def test_a_protocol_not_yet_evaluated_is_named_and_its_column_left_empty(tmp_path):
    protocol(tmp_path / "as-ran", {"CAI gaussian thesis": (700.0, [[100, 700.0]], 0.01)})
    (tmp_path / "tuned").mkdir()
    text = comparison.build(comparison.views_of(tmp_path))
    # A protocol with no evaluation run, and the tasks of one that has none there, are named.
    assert "Not yet evaluated: as-ran: ThesisTracking-v0, ThesisTrackingObstacle-v0; tuned: every task." in text
    assert "| CAI gaussian thesis | 0.705 [" in text
    assert "No protocol has evaluated TD3 beside a thesis-mode row yet." in text
    empty = comparison.build(comparison.views_of(tmp_path / "nothing"))
    assert "No protocol has evaluation runs yet" in empty
    assert np.isfinite(comparison.protocol_view(tmp_path / "as-ran")["estimates"]["CAI gaussian thesis"]["iqm"][0])


def test_a_part_evaluated_task_is_named_and_left_out_of_the_aggregate_not_the_rows_it_lacks(tmp_path):
    folder = tmp_path / "as-ran"
    protocol(folder, {"CAI gaussian thesis": (700.0, [[100, 700.0]], 0.01), "TD3": (800.0, [[100, 800.0]], 0.1)})
    # Both rows chosen on a second task; only CAI's first three seeds of it are recorded.
    other = "ThesisTracking-v0"
    for seed in range(3):
        records.save_run(folder, {**evaluated("CAI gaussian thesis", seed, -1.0, [[100, -1.0]], 0.01), "task": other,
                                  "run_id": f"{other}/CAI__seed{seed}"})  # fmt: skip
    references = {**REFERENCES, other: {"random": -5.0, "planned pursuit": 0.0}}
    (folder / "references.json").write_text(json.dumps(references))
    entry = {"trial": 0, "values": {}, "tuning_score": 0.0, "trials": 8}
    rows = {"CAI gaussian thesis": entry, "TD3": entry}
    (folder / "chosen.json").write_text(json.dumps({TASK: rows, other: rows}))
    view = comparison.protocol_view(folder)
    assert view["tasks"] == [TASK] and set(view["estimates"]) == {"CAI gaussian thesis", "TD3"}
    assert view["partial"] == {other: (3, 20)}
    text = comparison.build(comparison.views_of(tmp_path))
    assert f"left out of the aggregate until their runs are all recorded: as-ran: {other} (3 of 20 runs)." in text
    assert "Not yet evaluated: as-ran: ThesisTrackingObstacle-v0; tuned: every task." in text  # no row chosen there
    assert "| TD3 | 0.805 [" in text  # 800..809: seeds 2-7
    # The protocol's own report says the same in its headline.
    headline = report.build_report(folder, figures=False).split("## Headline")[1].split("## ")[0]
    assert f"Over {TASK}, the tasks whose evaluation is complete; part-evaluated" in headline
    assert f"recorded: {other} (3 of 20 runs)." in headline and "| TD3 | 10 | 0.805 [" in headline
    tracking = report.build_report(folder, figures=False).split(f"\n## {other}\n")[1]
    assert "**Part-evaluated**: 3 of the evaluation's 20 runs are recorded." in tracking
