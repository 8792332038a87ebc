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


def test_score_matrices_count_a_diverged_run_as_random_and_keep_only_labels_on_every_task():
    finals = {
        "CAI": {"ThesisCartPole-v0": [1000.0, None, 500.0], "ThesisTracking-v0": [-1.0, -3.0, -5.0, -2.0]},
        "WF": {"ThesisCartPole-v0": [0.0, 250.0], "ThesisTracking-v0": [-5.0, -4.0]},
        "TD3": {"ThesisCartPole-v0": [1000.0]},  # no tracking run: left out of the aggregate
    }
    matrices, tasks = statistics.score_matrices(finals, REFERENCES)
    assert tasks == ["ThesisCartPole-v0", "ThesisTracking-v0"] and set(matrices) == {"CAI", "WF"}
    # Each label keeps the runs of its sparsest task: CAI's 3 are not cut to WF's 2.
    runs = {label: matrix.shape[0] for label, matrix in matrices.items()}
    assert runs == {"CAI": 3, "WF": 2}
    np.testing.assert_allclose(matrices["CAI"], [[1.0, 1.0], [0.0, 0.5], [0.5, 0.0]])  # runs x tasks
    np.testing.assert_allclose(matrices["WF"], [[0.0, 0.0], [0.25, 0.25]])
    # rliable takes the two sides of a probability of improvement at their own lengths.
    assert 0.0 <= statistics.probability_of_improvement(matrices["CAI"], matrices["WF"])[0] <= 1.0
    assert report._runs_text(runs) == "3 runs per task and method (the first seeds), except 2 for WF"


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
    claim = "| CAI best of the four | CAI gaussian thesis > WF gaussian thesis | 3, 3 | 1.000 [1.000, 1.000] | holds |"
    assert claim in text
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
