"""The report's statistics (rliable) and its aggregate view, on runs whose numbers are known."""

import json

import numpy as np
import pytest

from benchmarks import records, report, statistics

REFERENCES = {
    "ThesisCartPole-v0": {"random": 0.0, "linear (LQR)": 1000.0},
    "ThesisTracking-v0": {"random": -5.0, "greedy pursuit": -1.0},
}


@pytest.fixture(autouse=True)
def few_replications(monkeypatch):
    monkeypatch.setattr(statistics, "REPS", 300)


def test_normalised_scores_run_from_random_to_the_reference_controller():
    assert statistics.normalize(0.0, REFERENCES["ThesisCartPole-v0"]) == 0.0
    assert statistics.normalize(500.0, REFERENCES["ThesisCartPole-v0"]) == 0.5
    assert statistics.normalize(-1.0, REFERENCES["ThesisTracking-v0"]) == 1.0
    assert statistics.normalize(-0.2, REFERENCES["ThesisTracking-v0"]) == pytest.approx(1.2)  # above the reference
    with pytest.raises(ValueError, match="references"):
        statistics.normalize(1.0, {"random": 0.0})


def test_score_matrices_count_diverged_and_collapsed_runs_as_random_and_keep_only_labels_on_every_task():
    finals = {
        "CAI": {"ThesisCartPole-v0": [1000.0, None, 500.0], "ThesisTracking-v0": [-1.0, -3.0, -9.0, -2.0]},
        "WF": {"ThesisCartPole-v0": [0.0, 250.0], "ThesisTracking-v0": [-5.0, -4.0]},
        "TD3": {"ThesisCartPole-v0": [1000.0]},  # no tracking run: left out of the aggregate
    }
    matrices, tasks = statistics.score_matrices(finals, REFERENCES)
    assert tasks == ["ThesisCartPole-v0", "ThesisTracking-v0"] and set(matrices) == {"CAI", "WF"}
    # Each label keeps the runs of its sparsest task: CAI's 3 are not cut to WF's 2.
    runs = {label: matrix.shape[0] for label, matrix in matrices.items()}
    assert runs == {"CAI": 3, "WF": 2}
    # runs x tasks; CAI's −9 on tracking (−1 normalised, below random) is floored at 0 like its diverged run
    np.testing.assert_allclose(matrices["CAI"], [[1.0, 1.0], [0.0, 0.5], [0.5, 0.0]])
    np.testing.assert_allclose(matrices["WF"], [[0.0, 0.0], [0.25, 0.25]])
    # rliable takes the two sides of a probability of improvement at their own lengths.
    assert 0.0 <= statistics.probability_of_improvement(matrices["CAI"], matrices["WF"])[0] <= 1.0
    assert report._runs_text(runs) == "3 runs per task and method (the first seeds), except 2 for WF"


def test_score_matrices_of_an_evaluation_leave_out_a_part_evaluated_task_not_the_rows_it_lacks():
    # Both rows are chosen on both tasks, on 3 seeds each; the tracking runs are all recorded, the cart pole's
    # are part-way (CAI 3 of 3, WF 1 of 3).
    finals = {
        "CAI": {"ThesisCartPole-v0": [1000.0, 500.0, 0.0], "ThesisTracking-v0": [-1.0, -3.0, -2.0, -4.0]},
        "WF": {"ThesisCartPole-v0": [250.0], "ThesisTracking-v0": [-5.0, -4.0, -3.0]},
    }
    expected = {task: {"CAI": 3, "WF": 3} for task in ("ThesisCartPole-v0", "ThesisTracking-v0")}
    # CAI's fourth tracking run is beyond the evaluation's count: not counted.
    assert statistics.evaluation_progress(finals, expected) == {
        "ThesisCartPole-v0": (4, 6),
        "ThesisTracking-v0": (6, 6),
    }
    matrices, tasks = statistics.score_matrices(finals, REFERENCES, expected)
    assert tasks == ["ThesisTracking-v0"] and set(matrices) == {"CAI", "WF"}
    np.testing.assert_allclose(matrices["WF"][:, 0], [0.0, 0.25, 0.5])
    # Without the evaluation's count, the same scores keep every task and only the rows on all of them.
    assert statistics.score_matrices(finals, REFERENCES)[1] == ["ThesisCartPole-v0", "ThesisTracking-v0"]
    # Once the cart pole's runs are all recorded it enters.
    finals["WF"]["ThesisCartPole-v0"] += [0.0, None]
    assert statistics.score_matrices(finals, REFERENCES, expected)[1] == ["ThesisCartPole-v0", "ThesisTracking-v0"]


def test_aggregate_iqm_trims_a_quarter_at_each_end():
    scores = np.array([[0.0], [1.0], [2.0], [3.0], [4.0], [5.0], [6.0], [100.0]])  # 8 runs, 1 task
    estimates = statistics.aggregates({"x": scores})["x"]
    assert estimates["iqm"][0] == pytest.approx(3.5)  # mean of 2, 3, 4, 5
    assert estimates["mean"][0] == pytest.approx(121 / 8)
    assert estimates["median"][0] == pytest.approx(121 / 8)  # rliable's median: of the tasks' mean scores
    low, high = estimates["iqm"][1:]
    assert low <= 3.5 <= high


def test_probability_of_improvement_and_its_verdict():
    better, worse = np.array([[3.0, 3.0], [4.0, 4.0]]), np.array([[1.0, 1.0], [2.0, 2.0]])
    probability = statistics.probability_of_improvement(better, worse)
    assert probability == (1.0, 1.0, 1.0)
    assert statistics.verdict(probability) == "holds"
    assert statistics.verdict(statistics.probability_of_improvement(worse, better)) == "reversed"
    mixed = statistics.probability_of_improvement(np.array([[1.0], [4.0]]), np.array([[2.0], [3.0]]))
    assert mixed[0] == 0.5 and statistics.verdict(mixed) == "not settled"
    assert statistics.verdict((0.7, 0.51, 0.9)) == "holds"
    assert statistics.verdict((0.6, 0.45, 0.75)) == statistics.verdict((0.4, 0.25, 0.55)) == "not settled"
    assert statistics.verdict((0.3, 0.1, 0.49)) == "reversed"


def test_curve_band_is_the_median_over_runs_at_each_evaluation():
    scores = np.array([[0.0, 1.0, 2.0], [0.0, 3.0, 4.0], [0.0, 5.0, 9.0]])
    median, low, high = statistics.curve_band(scores)
    np.testing.assert_allclose(median, [0.0, 3.0, 4.0])
    assert (low <= median).all() and (median <= high).all() and high[1] <= 5.0


def saved(label, task, seed, final, curve, failed=None):
    return {
        "run_id": f"{task}/{label.replace(' ', '__')}__seed{seed}",
        "label": label, "method": label.split()[0], "task": task, "seed": seed, "steps": 20, "sitting": "s",
        "failed": failed, "final_score": final, "final_scores": [] if failed else [final],
        "solved": False, "curve": curve, "steps_per_second": 100.0,
    }  # fmt: skip


def test_report_gives_the_aggregate_the_claims_and_who_reaches_the_level_first_in_cpu_seconds(tmp_path):
    runs = []
    for seed in range(3):
        for task, good, bad in (("ThesisCartPole-v0", 900.0, 100.0), ("ThesisTracking-v0", -1.5, -4.5)):
            # CAI gets to the level at step 10 after 2 CPU-seconds; TD3 at step 10 too, after 50.
            level = 500.0 if task == "ThesisCartPole-v0" else -1.0
            runs.append(saved("CAI gaussian thesis", task, seed, good, [[10, level, 2.0], [20, good, 4.0]]))
            runs.append(saved("WF gaussian thesis", task, seed, bad, [[10, bad, 3.0], [20, bad, 6.0]]))
            runs.append(saved("WF epsilon_greedy thesis", task, seed, bad, [[10, bad, 3.0], [20, bad, 6.0]]))
            runs.append(saved("TD3", task, seed, good, [[5, bad, 25.0], [10, level, 50.0]]))
    for run in runs:
        records.save_run(tmp_path, run)
    (tmp_path / "references.json").write_text(json.dumps(REFERENCES))
    text = report.build_report(tmp_path, figures=True)

    assert "## All tasks together" in text and "3 runs per task" in text
    # CAI: 0.9 on the cart pole and (−1.5 + 5) / 4 = 0.875 on tracking: IQM of 0.9 x3, 0.875 x3.
    assert "| CAI gaussian thesis | 3 | 0.887 [" in text
    # Three seeds a side: the claim is shown, with its degenerate interval flagged, but gets no verdict.
    claim = (
        "| CAI best of the four | CAI gaussian thesis > WF gaussian thesis | 3, 3 | 1.000 [1.000, 1.000] *degenerate* |"
    )
    assert claim + " +0.775 | – | – | no verdict (fewer than 10 seeds) |" in text
    assert "on evaluation episodes seeded from 10000: the same episodes the tuning studies scored" in text
    # The exploration claim says that its epsilon-greedy rows run the Gaussian-tuned files.
    assert "| Gaussian exploration better than ε-greedy | WF gaussian thesis > WF epsilon_greedy thesis |" in text
    assert "compares a tuned Gaussian setting with an untuned ε-greedy one" in text
    assert "with ε decaying from 1 to 0.01 over the run (the thesis's schedule) in place of" in text
    assert "First to the level: in steps, **TD3** (10)" not in text  # CAI ties TD3 at step 10
    assert "in CPU-seconds, **CAI gaussian thesis** (2.0)" in text
    assert "| CAI gaussian thesis | " in text and "| 3/3 | 10 | 2.0 |" in text
    for figure in ("aggregate.png", "profiles.png", "ThesisTracking-v0.png"):
        assert (tmp_path / "figures" / figure).stat().st_size > 1000


def test_the_epsilon_schedule_is_read_from_the_runs_hyperparameters():
    curve = [[20, 0.0, 1.0]]
    plain = saved("WF epsilon_greedy thesis", "ThesisTracking-v0", 0, 0.0, curve)  # no hyperparams: defaults
    gaussian = dict(
        saved("WF gaussian thesis", "ThesisTracking-v0", 0, 0.0, curve), hyperparams={"exploration_fraction": 0.1}
    )
    assert (
        report.epsilon_schedule([plain, gaussian]) == "ε decaying from 1 to 0.01 over the run (the thesis's schedule)"
    )
    changed = dict(plain, hyperparams={"exploration_final_eps": 0.05, "exploration_fraction": 0.5})
    assert report.epsilon_schedule([changed]) == "ε decaying from 1 to 0.05 over the first 50% of the run"
    both = report.epsilon_schedule([plain, changed])
    assert (
        both.startswith("ε decaying as their files set it (from 1 to 0.01 over the run") and "; from 1 to 0.05" in both
    )


def test_an_interval_depends_only_on_its_scores():
    # rliable draws its bootstrap indices from NumPy's global generator: what ran before, and the
    # labels ahead in the same call, must not move an interval.
    rng = np.random.default_rng(1)
    x, y = rng.normal(size=(10, 3)), rng.normal(size=(3, 3))
    first = statistics.probability_of_improvement(x, y)
    np.random.seed(123)
    np.random.random(1000)
    assert statistics.probability_of_improvement(x, y) == first
    alone = statistics.aggregates({"b": x})["b"]
    assert statistics.aggregates({"a": y, "b": x})["b"] == alone
    np.random.seed(7)
    state = np.random.get_state()
    statistics.aggregates({"b": x})
    after = np.random.get_state()
    assert state[0] == after[0] and np.array_equal(state[1], after[1]) and state[2:] == after[2:]  # left as found


def test_holm_adjusts_step_down_and_keeps_the_given_order():
    adjusted, rejected = statistics.holm([0.01, 0.04, 0.03, 0.005])
    # sorted: 0.005 x 4 = 0.02, 0.01 x 3 = 0.03, 0.03 x 2 = 0.06, 0.04 x 1 = 0.04 -> raised to 0.06 (monotone)
    np.testing.assert_allclose(adjusted, [0.03, 0.06, 0.06, 0.02])
    assert rejected == [True, False, False, True]
    assert statistics.holm([0.6, 0.9]) == ([1.0, 1.0], [False, False])  # capped at 1


def test_permutation_p_value_of_separated_tied_and_overlapping_rows():
    rng = np.random.default_rng(3)
    low = rng.normal(size=(10, 2))
    # Complete separation on both tasks: only the observed labelling (and its mirror) is as extreme.
    assert statistics.permutation_p_value(low + 10.0, low, permutations=2000) == pytest.approx(1 / 2001)
    # The same scores on both sides: P(X > Y) = 0.5 exactly, and every relabelling is at least as far from it.
    assert statistics.permutation_p_value(low, low[::-1], permutations=500) == 1.0
    shifted = statistics.permutation_p_value(low + 0.8, low, permutations=2000)
    assert 1 / 2001 < shifted < 0.05
    assert statistics.permutation_p_value(low + 0.8, low, permutations=2000) == shifted  # seeded
    with pytest.raises(ValueError, match="runs x tasks"):
        statistics.permutation_p_value(low, low[:, :1])


def test_a_degenerate_interval_is_one_of_no_width():
    assert statistics.degenerate((0.833, 0.833, 0.833))
    assert not statistics.degenerate((0.7, 0.515, 0.85))


def curve_run(seed, curve, failed=None):
    run = saved("CAI gaussian thesis", "ThesisCartPole-v0", seed, curve[-1][1], curve, failed)
    return dict(run, final_score=None) if failed else run


def test_time_to_the_level_counts_every_seed_a_non_reaching_one_as_never():
    reaching = curve_run(0, [[10, 600.0, 2.0], [20, 700.0, 4.0]])
    late = curve_run(1, [[10, 100.0, 2.0], [20, 600.0, 4.0]])
    never = curve_run(2, [[10, 100.0, 2.0], [20, 200.0, 4.0]])
    diverged = curve_run(3, [[10, 600.0, 2.0]], failed="diverged")
    two_of_three = report.summarize_method([reaching, late, never], 500.0)
    assert two_of_three["reached"] == 2 and two_of_three["seeds"] == 3
    assert two_of_three["steps_to_level"] == 20.0 and two_of_three["cpu_to_level"] == 4.0  # median of 10, 20, never
    one_of_three = report.summarize_method([reaching, never, diverged], 500.0)
    assert one_of_three["reached"] == 1 and one_of_three["steps_to_level"] is None  # most seeds never got there
    assert one_of_three["cpu_to_level"] is None
    # A row one seed of which got there fast is not first against a row every seed of which got there later.
    summaries = {
        "fast once": one_of_three,
        "slow always": report.summarize_method([late, dict(late, seed=4), dict(late, seed=5)], 500.0),
    }
    assert "**slow always** (20)" in report.first_to_level(summaries) and "fast once" not in report.first_to_level(
        summaries
    )


def test_claims_with_ten_seeds_get_holm_adjusted_verdicts(tmp_path):
    rng = np.random.default_rng(0)
    runs = []
    for seed in range(10):
        for task, span in (("ThesisCartPole-v0", 1000.0), ("ThesisTracking-v0", 4.0)):
            low = -5.0 if task == "ThesisTracking-v0" else 0.0
            good, bad, near = (low + span * value for value in (0.9 + 0.05 * rng.random(), 0.2, 0.2 + 0.01 * seed))
            curve = lambda final: [[10, final, 1.0], [20, final, 2.0]]  # noqa: E731
            runs.append(saved("CAI gaussian thesis", task, seed, good, curve(good)))
            runs.append(saved("WF gaussian thesis", task, seed, bad, curve(bad)))
            runs.append(saved("ADHDP gaussian thesis", task, seed, near, curve(near)))
    for run in runs:
        records.save_run(tmp_path, run)
    (tmp_path / "references.json").write_text(json.dumps(REFERENCES))
    text = report.build_report(tmp_path, figures=False)
    rows = {line.split(" | ")[1]: line for line in text.splitlines() if line.startswith("| CAI best of the four")}
    assert rows["CAI gaussian thesis > WF gaussian thesis"].endswith("| holds |")
    assert "*degenerate*" in rows["CAI gaussian thesis > WF gaussian thesis"]
    # Two claims in the family, each p about 1/10001: Holm doubles the smaller.
    assert (
        "| 0.0001 | 0.0002 | holds |"
        in rows["CAI gaussian thesis > ADHDP gaussian thesis"] + rows["CAI gaussian thesis > WF gaussian thesis"]
    )
    assert "across the 2 claims of this report" in text
