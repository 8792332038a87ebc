"""The report's statistics, from rliable (Agarwal et al., "Deep reinforcement learning at the edge
of the statistical precipice", 2021), the field's library for them:

- per task, the mean and the interquartile mean (IQM) of the final scores, each with a 95%
  stratified-bootstrap interval (percentile method);
- across tasks, on scores normalised between the random policy (0) and the task's reference
  controller (1): IQM (over all runs x tasks), median (rliable's: of the tasks' mean scores) and
  mean with their intervals, performance profiles (the fraction of
  runs above each normalised score τ), and the probability of improvement P(X > Y) of one method
  over another, averaged over the tasks, with its interval;
- learning curves: the median over seeds at each evaluation with its interval;
- for the claims, a permutation test of P(X > Y) = 0.5 and Holm's step-down correction across the
  claims of a report (the family-wise error rate at ``ALPHA``), and a flag on a degenerate interval.

Normalised scores have a floor at 0, the random policy's score: a diverged run and a run that ends
below random both count 0, so a method is not ranked by how far below random it collapses.

Bootstraps use ``REPS`` replications and a fixed seed for each estimate, so a report made twice
from the same runs is the same report, and an interval depends only on the scores it is of.
"""

import warnings
from typing import Any

import numpy as np

REPS = 2000
CONFIDENCE = 0.95
FLOOR = 0.0  # normalised: the random policy
ALPHA = 0.05  # the family-wise error rate of a report's claims (Holm)
PERMUTATIONS = 10_000
MIN_VERDICT_SEEDS = 10  # a row with fewer seeds than this enters no verdict


SEED = 0


def _interval_estimates(score_dict: dict[str, Any], func: Any) -> tuple[dict[str, Any], dict[str, Any]]:
    """rliable's ``get_interval_estimates`` with the report's replications and coverage, each key's
    bootstrap drawn from the same seed.

    rliable 1.2's stratified bootstraps take a ``random_state`` but draw their resampling indices
    from NumPy's global generator (``np.random.choice`` in ``update_indices``), so with one call
    for all keys an interval depended on what the process had drawn before and on the keys ahead of
    it in the dict. Each key is therefore bootstrapped in a call of its own with the global
    generator seeded with ``SEED``, and the generator's state is put back afterwards.
    """
    from rliable import library as rly

    points: dict[str, Any] = {}
    intervals: dict[str, Any] = {}
    saved = np.random.get_state()
    try:
        for key, scores in score_dict.items():
            np.random.seed(SEED)
            with warnings.catch_warnings():  # arch's notice that RandomState gives way to Generator one day
                warnings.simplefilter("ignore", FutureWarning)
                point, interval = rly.get_interval_estimates(
                    {key: scores}, func, reps=REPS, confidence_interval_size=CONFIDENCE,
                    random_state=np.random.RandomState(SEED),
                )  # fmt: skip
            points[key], intervals[key] = point[key], interval[key]
    finally:
        np.random.set_state(saved)
    return points, intervals


def _estimate(scores: np.ndarray | tuple[np.ndarray, ...], func: Any) -> tuple[float, float, float]:
    """rliable's point estimate and stratified-bootstrap interval of ``func`` over ``scores``."""
    points, intervals = _interval_estimates({"x": scores}, func)
    return float(np.ravel(points["x"])[0]), float(np.ravel(intervals["x"])[0]), float(np.ravel(intervals["x"])[1])


def task_estimates(values: np.ndarray) -> dict[str, tuple[float, float, float]]:
    """Mean and IQM of one method's final scores on one task, each as (point, low, high)."""
    from rliable import metrics

    scores = np.asarray(values, dtype=float).reshape(-1, 1)  # runs x 1 task
    if len(scores) == 1:
        value = float(scores[0, 0])
        return {"mean": (value, value, value), "iqm": (value, value, value)}
    return {
        "mean": _estimate(scores, lambda x: np.array([metrics.aggregate_mean(x)])),
        "iqm": _estimate(scores, lambda x: np.array([metrics.aggregate_iqm(x)])),
    }


# The controllers a normalised score puts at 1 where a results folder has them (the protocols' folders,
# ``benchmarks.scoring.UPPER_REFERENCES``); else the folder's one controller besides random.
UPPER_NAMES = ("planned pursuit", "linear (LQR)")


def reference_name(references: dict[str, float]) -> str | None:
    """The name of a task's upper reference: planned pursuit or the LQR controller where recorded, else the
    one controller not random (greedy pursuit in the suites' folders)."""
    for name in UPPER_NAMES:
        if name in references:
            return name
    others = [name for name in references if name != "random"]
    return others[0] if others else None


def reference_score(references: dict[str, float]) -> float | None:
    """A task's upper reference's score (:func:`reference_name`)."""
    name = reference_name(references)
    return None if name is None else references[name]


def normalize(score: float, references: dict[str, float]) -> float:
    """``score`` on the scale random = 0, reference controller = 1."""
    reference = reference_score(references)
    if reference is None or "random" not in references or reference == references["random"]:
        raise ValueError(f"references={references!r}: expected 'random' and a reference controller's score")
    return (score - references["random"]) / (reference - references["random"])


def floored(scores: list[float | None], references: dict[str, float]) -> np.ndarray:
    """One task's scores normalised (:func:`normalize`) and floored at ``FLOOR``; a diverged run (None)
    scores the floor, as a run that ends below random does."""
    return np.array([FLOOR if s is None else max(FLOOR, normalize(s, references)) for s in scores], dtype=float)


def evaluation_progress(
    finals: dict[str, dict[str, list[float | None]]], expected: dict[str, dict[str, int]]
) -> dict[str, tuple[int, int]]:
    """How far each task of an evaluation has come: {task: (runs recorded, runs the evaluation has)}.

    :param finals: as :func:`score_matrices` takes them
    :param expected: the complete evaluation, {task: {label: runs}} (a protocol's chosen rows times its
        evaluation seeds); a label's runs beyond its count are not counted
    """
    return {
        task: (
            sum(min(len(finals.get(label, {}).get(task, [])), runs) for label, runs in per_label.items()),
            sum(per_label.values()),
        )
        for task, per_label in expected.items()
    }


def score_matrices(
    finals: dict[str, dict[str, list[float | None]]],
    references: dict[str, dict[str, float]],
    expected: dict[str, dict[str, int]] | None = None,
) -> tuple[dict[str, np.ndarray], list[str]]:
    """Normalised final scores as rliable takes them: {label: runs x tasks}.

    ``finals[label][task]`` lists the label's final scores by seed (None for a diverged run). Scores are
    floored at ``FLOOR``, the random policy's 0: a diverged run and a run that ends below random count
    alike. Only labels with runs on every task that has both references (random and a controller)
    enter, so that every bootstrap is stratified over the same tasks. Each label keeps as many runs
    per task as it has on its sparsest task (its first seeds): the labels need not agree, since
    rliable resamples each label, and each side of a probability of improvement, on its own; a
    10-seed row is not cut to a 3-seed row's length.

    With ``expected`` (a protocol's complete evaluation, as :func:`evaluation_progress` takes it), only the
    tasks whose evaluation is complete enter: a task part-way through its runs is left out whole, rather
    than leaving out every label it has no runs of yet.

    :return: the matrices (a label's runs per task: its matrix's rows) and the tasks (columns)
    """

    def normalisable(task: str) -> bool:
        known = references.get(task, {})
        return "random" in known and reference_score(known) not in (None, known["random"])

    tasks = sorted({task for per_task in finals.values() for task in per_task if normalisable(task)})
    if expected is not None:
        progress = evaluation_progress(finals, expected)
        tasks = [task for task in tasks if task in progress and progress[task][0] == progress[task][1]]
    labels = [label for label, per_task in finals.items() if tasks and all(task in per_task for task in tasks)]
    runs = {label: min(len(finals[label][task]) for task in tasks) for label in labels}
    matrices = {}
    for label in labels:
        columns = [floored(finals[label][task][: runs[label]], references[task]) for task in tasks]
        matrices[label] = np.array(columns, dtype=float).T
    return matrices, tasks


def aggregates(matrices: dict[str, np.ndarray]) -> dict[str, dict[str, tuple[float, float, float]]]:
    """IQM, median and mean over runs and tasks of each label's normalised scores, with intervals."""
    from rliable import metrics

    def func(x: np.ndarray) -> np.ndarray:
        return np.array([metrics.aggregate_iqm(x), metrics.aggregate_median(x), metrics.aggregate_mean(x)])

    points, intervals = _interval_estimates(matrices, func)
    return {
        label: {
            name: (float(points[label][i]), float(intervals[label][0, i]), float(intervals[label][1, i]))
            for i, name in enumerate(("iqm", "median", "mean"))
        }
        for label in matrices
    }


def probability_of_improvement(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """P(X > Y): the chance that a run of X scores above a run of Y on a task, averaged over the
    tasks (Mann-Whitney U), with its stratified-bootstrap interval; ``x``, ``y``: runs x tasks."""
    from rliable import metrics

    return _estimate((np.asarray(x, dtype=float), np.asarray(y, dtype=float)), metrics.probability_of_improvement)


def verdict(probability: tuple[float, float, float]) -> str:
    """What an interval of P(X > Y) says: X ahead, Y ahead, or not settled by these seeds."""
    _, low, high = probability
    if low > 0.5:
        return "holds"
    if high < 0.5:
        return "reversed"
    return "not settled"


def performance_profiles(
    matrices: dict[str, np.ndarray], taus: np.ndarray
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """The fraction of runs (over all tasks) with a normalised score above each τ, with intervals."""
    from rliable import library as rly

    # rliable's create_performance_profile with its own score distribution, here with a fixed random state.
    return _interval_estimates(matrices, lambda scores: rly.score_distributions(scores, taus))


def curve_band(scores: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Median over runs at each evaluation and its interval; ``scores``: runs x evaluations."""
    scores = np.asarray(scores, dtype=float)
    if len(scores) == 1:
        return scores[0], scores[0], scores[0]
    # runs x 1 task x evaluations: the runs are resampled, each keeping its whole curve
    points, intervals = _interval_estimates({"x": scores[:, None, :]}, lambda x: np.median(x[:, 0, :], axis=0))
    return points["x"], intervals["x"][0], intervals["x"][1]


def permutation_p_value(x: np.ndarray, y: np.ndarray, permutations: int | None = None) -> float:
    """The two-sided p-value of P(X > Y) = 0.5 (``x``, ``y``: runs x tasks): the share of relabellings,
    within each task, of the pooled runs into groups of X's and Y's sizes whose P(X > Y), averaged over the
    tasks, lies at least as far from 0.5 as the observed one (the observed labelling counted once, so the
    p-value is never 0). A fixed seed: the same scores give the same p-value.

    :param permutations: relabellings drawn (``PERMUTATIONS`` by default)
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.ndim != 2 or y.ndim != 2 or x.shape[1] != y.shape[1] or not len(x) or not len(y):
        raise ValueError(f"x and y must be runs x tasks with the same tasks, got shapes {x.shape} and {y.shape}")
    permutations = PERMUTATIONS if permutations is None else permutations
    rng = np.random.default_rng(SEED)
    n, pooled = len(x), np.concatenate([x, y])

    def improvement(columns: np.ndarray) -> np.ndarray:
        """P(X > Y) + P(X = Y) / 2 (the Mann-Whitney U over n m), per draw: ``columns`` is draws x runs."""
        a, b = columns[:, :n, None], columns[:, None, n:]
        return (a > b).mean(axis=(1, 2)) + 0.5 * (a == b).mean(axis=(1, 2))

    observed = float(np.mean([improvement(pooled[None, :, t])[0] for t in range(pooled.shape[1])]))
    extreme, done = 0, 0
    while done < permutations:
        draws = min(1000, permutations - done)
        per_task = []
        for t in range(pooled.shape[1]):
            order = np.argsort(rng.random((draws, len(pooled))), axis=1)  # each task relabelled on its own
            per_task.append(improvement(pooled[:, t][order]))
        values = np.mean(per_task, axis=0)
        extreme += int(np.sum(np.abs(values - 0.5) >= abs(observed - 0.5) - 1e-12))
        done += draws
    return (extreme + 1) / (permutations + 1)


def holm(p_values: list[float], alpha: float = ALPHA) -> tuple[list[float], list[bool]]:
    """Holm's step-down correction: the adjusted p-values (in the given order) and which are rejected at
    family-wise error rate ``alpha``. Sorted ascending, p_(k) is compared with alpha / (m - k + 1), and every
    hypothesis after the first that is not rejected is kept."""
    m = len(p_values)
    order = sorted(range(m), key=lambda i: p_values[i])
    adjusted = [0.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p_values[i]))
        adjusted[i] = running
    return adjusted, [value <= alpha for value in adjusted]


def degenerate(interval: tuple[float, float, float], tolerance: float = 1e-9) -> bool:
    """Whether a bootstrap interval has no width: every resample gave the same value (complete
    separation of the two rows' runs, or ties), so it says nothing of the uncertainty."""
    return interval[2] - interval[1] <= tolerance
