"""The report's figures, drawn from the saved runs with matplotlib (intervals from rliable).

- ``learning_curves``: one figure per task, small multiples: a panel per thesis method (Wire
  Fitting; ADHDP and its delayed version; Interpolating Actors and its delayed version; CAI and
  CACLA+Var), each with its variants and the baselines, the median over seeds with its 95%
  interval; the top row against training steps, the bottom row against training CPU-seconds
  (log scale: the methods' costs per step differ by more than ten times): on the compute axis
  (``benchmarks.compute``) where it was measured, else the runs' own.
- ``aggregate``: IQM, median and mean of the normalised final scores with their intervals.
- ``profiles``: performance profiles, the fraction of runs above each normalised score.
- ``aggregate_protocols`` and ``profiles_protocols``: the IQMs and the profiles, a panel per protocol.

A method has the same colour in every figure (``COLORS``); the exploration and the mode are the
line style (``LINESTYLES``).
"""

from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks import statistics
from benchmarks.atomic import save_figure
from benchmarks.configs import BASELINES, TASKS

COLORS = {
    "WF": "tab:blue",
    "ADHDP": "tab:orange",
    "ADHDP-delayed": "tab:brown",
    "IA": "tab:green",
    "IA-delayed": "tab:olive",
    "CAI": "tab:red",
    "CAI-var": "tab:purple",
    "DDPG": "tab:gray",
    "TD3": "black",
    "TQC": "tab:cyan",
    "SAC": "tab:pink",
}
LINESTYLES = {
    ("gaussian", "thesis"): "-",
    ("epsilon_greedy", "thesis"): ":",
    ("gaussian", "replay"): "--",
    ("epsilon_greedy", "replay"): "-.",
}
PANELS = {
    "Wire Fitting": ("WF",),
    "ADHDP": ("ADHDP", "ADHDP-delayed"),
    "Interpolating Actors": ("IA", "IA-delayed"),
    "CAI": ("CAI", "CAI-var"),
}


def color(label: str) -> str:
    """The colour of a label's method (``"CAI-var gaussian thesis"`` -> CACLA+Var's)."""
    return COLORS.get(label.split()[0], "gold")


def linestyle(label: str) -> str:
    parts = label.split()
    return LINESTYLES.get(tuple(parts[1:3]), "-") if len(parts) == 3 else "-"


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def curve_arrays(group: list[dict[str, Any]]) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Steps, scores (runs x evaluations) and the median CPU-seconds at each evaluation (None if
    the runs predate the CPU column), over the evaluations every run has."""
    length = min(len(run["curve"]) for run in group)
    steps = np.array([point[0] for point in group[0]["curve"][:length]], dtype=float)
    scores = np.array([[point[1] for point in run["curve"][:length]] for run in group], dtype=float)
    if all(len(point) > 2 for run in group for point in run["curve"][:length]):
        cpu = np.median([[point[2] for point in run["curve"][:length]] for run in group], axis=0)
    else:
        cpu = None
    return steps, scores, cpu


def learning_curves(task: str, runs: list[dict[str, Any]], out: Path, compute: dict[str, float] | None = None) -> None:
    """Small multiples of one task's learning curves (see the module's docstring).

    :param compute: each label's CPU-seconds per step on the compute axis (``benchmarks.compute``):
        the lower row then puts an evaluation at step s at s times it, and leaves off the labels
        without one; None: the runs' own CPU-seconds
    """
    plt = _pyplot()
    by_label: dict[str, list[dict]] = defaultdict(list)
    for run in runs:
        if run["curve"] and not run["failed"]:
            by_label[run["label"]].append(run)
    baselines = sorted(label for label in by_label if label in BASELINES)
    panels = [
        (title, sorted(label for label in by_label if label.split()[0] in methods)) for title, methods in PANELS.items()
    ]
    panels = [(title, labels) for title, labels in panels if labels] or [("baselines", [])]
    arrays = {label: curve_arrays(group) for label, group in by_label.items()}
    if compute:
        arrays = {
            label: (steps, scores, steps * compute[label] if label in compute else None)
            for label, (steps, scores, _) in arrays.items()
        }
        with_cpu = any(cpu is not None for _, _, cpu in arrays.values())
    else:
        with_cpu = all(cpu is not None for _, _, cpu in arrays.values())
    rows = 2 if with_cpu else 1  # runs saved before the CPU column have the steps row only
    fig, axes = plt.subplots(rows, len(panels), figsize=(3.6 * len(panels), 3.3 * rows), dpi=110, squeeze=False)
    for column, (title, labels) in enumerate(panels):
        for label in labels + baselines:
            steps, scores, cpu = arrays[label]
            median, low, high = statistics.curve_band(scores)
            style = {"color": color(label), "linestyle": linestyle(label), "linewidth": 1.3}
            for row, x in ((0, steps), (1, cpu))[:rows]:
                if x is None:  # not on the compute axis
                    continue
                axes[row, column].plot(x, median, label=label, **style)
                axes[row, column].fill_between(x, low, high, color=color(label), alpha=0.12, linewidth=0)
        axes[0, column].set_title(title, fontsize=9)
        axes[0, column].set_xlabel("training steps", fontsize=8)
        if with_cpu:
            axes[1, column].set_xlabel(
                "training CPU-seconds (compute axis)" if compute else "training CPU-seconds", fontsize=8
            )
            axes[1, column].set_xscale("log")
        axes[0, column].legend(fontsize=5.5, loc="best")
        for row in range(rows):
            axes[row, column].tick_params(labelsize=7)
    for row in range(rows):
        axes[row, 0].set_ylabel(TASKS[task].unit, fontsize=8)
    fig.suptitle(f"{task}: median over seeds, 95% interval", fontsize=10)
    fig.tight_layout()
    save_figure(fig, out)
    plt.close(fig)


def aggregate(estimates: dict[str, dict[str, tuple[float, float, float]]], out: Path) -> None:
    """IQM, median and mean of the normalised scores per label, as intervals, best IQM on top."""
    plt = _pyplot()
    labels = sorted(estimates, key=lambda label: estimates[label]["iqm"][0])
    fig, axes = plt.subplots(1, 3, figsize=(11, 0.28 * len(labels) + 1.4), dpi=110, sharey=True)
    for axis, name in zip(axes, ("iqm", "median", "mean"), strict=True):
        for row, label in enumerate(labels):
            point, low, high = estimates[label][name]
            axis.barh(row, high - low, left=low, height=0.6, color=color(label), alpha=0.75)
            axis.plot([point, point], [row - 0.3, row + 0.3], color="black", linewidth=1.2)
        axis.set_title({"iqm": "IQM", "median": "median", "mean": "mean"}[name], fontsize=9)
        axis.axvline(0, color="gray", linewidth=0.6, linestyle=":")
        axis.axvline(1, color="gray", linewidth=0.6, linestyle=":")
        axis.set_xlabel("normalised score (random 0, reference 1)", fontsize=7)
        axis.tick_params(labelsize=7)
    axes[0].set_yticks(range(len(labels)), labels, fontsize=7)
    fig.tight_layout()
    save_figure(fig, out)
    plt.close(fig)


def _taus(matrices: list[dict[str, np.ndarray]]) -> np.ndarray:
    values = [m for group in matrices for m in group.values()]
    top = max(1.2, max(float(m.max()) for m in values))
    return np.linspace(min(0.0, min(float(m.min()) for m in values)), top, 61)


def _profile_panel(ax: Any, matrices: dict[str, np.ndarray], taus: np.ndarray) -> None:
    points, intervals = statistics.performance_profiles(matrices, taus)
    for label in sorted(matrices):
        ax.plot(taus, points[label], color=color(label), linestyle=linestyle(label), label=label, linewidth=1.3)
        ax.fill_between(taus, intervals[label][0], intervals[label][1], color=color(label), alpha=0.1, linewidth=0)
    ax.set_xlabel("normalised score τ (random 0, reference controller 1)")
    ax.legend(fontsize=5.5, ncol=2, loc="best")


def profiles(matrices: dict[str, np.ndarray], out: Path) -> None:
    """Performance profiles with their intervals."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.5), dpi=110)
    _profile_panel(ax, matrices, _taus([matrices]))
    ax.set_ylabel("fraction of runs with score > τ")
    fig.tight_layout()
    save_figure(fig, out)
    plt.close(fig)


def profiles_protocols(matrices: dict[str, dict[str, np.ndarray]], out: Path) -> None:
    """Performance profiles, a panel per protocol (``{protocol: {label: runs x tasks}}``), on one τ axis."""
    plt = _pyplot()
    taus = _taus(list(matrices.values()))
    fig, axes = plt.subplots(1, len(matrices), figsize=(6.5 * len(matrices), 4.5), dpi=110, sharey=True, squeeze=False)
    for ax, (name, group) in zip(axes[0], matrices.items(), strict=True):
        _profile_panel(ax, group, taus)
        ax.set_title(name, fontsize=9)
    axes[0, 0].set_ylabel("fraction of runs with score > τ")
    fig.tight_layout()
    save_figure(fig, out)
    plt.close(fig)


def aggregate_protocols(estimates: dict[str, dict[str, dict[str, tuple[float, float, float]]]], out: Path) -> None:
    """The aggregate IQM with its interval, a panel per protocol (``{protocol: {label: estimates}}``), the
    rows in the same order in every panel: the last protocol's ranking, best on top."""
    plt = _pyplot()
    names = list(estimates)
    labels: list[str] = []
    for name in reversed(names):
        for label in sorted(estimates[name], key=lambda label: -estimates[name][label]["iqm"][0]):
            if label not in labels:
                labels.append(label)
    labels.reverse()  # barh draws the first row at the bottom
    fig, axes = plt.subplots(
        1, len(names), figsize=(4.5 * len(names) + 2, 0.28 * len(labels) + 1.4), dpi=110, sharey=True, squeeze=False
    )
    for axis, name in zip(axes[0], names, strict=True):
        for row, label in enumerate(labels):
            if label not in estimates[name]:
                continue
            point, low, high = estimates[name][label]["iqm"]
            axis.barh(row, high - low, left=low, height=0.6, color=color(label), alpha=0.75)
            axis.plot([point, point], [row - 0.3, row + 0.3], color="black", linewidth=1.2)
        axis.set_title(f"{name}: IQM", fontsize=9)
        for edge in (0, 1):
            axis.axvline(edge, color="gray", linewidth=0.6, linestyle=":")
        axis.set_xlabel("normalised score (random 0, best controller 1)", fontsize=7)
        axis.tick_params(labelsize=7)
    axes[0, 0].set_yticks(range(len(labels)), labels, fontsize=7)
    fig.tight_layout()
    save_figure(fig, out)
    plt.close(fig)
