"""The benchmark report, made from the saved runs alone: ``report.md`` and one figure per task.

    python -m benchmarks.report results/quick

Per task, in the thesis's two forms:

- **final results**: the score at the end of training, mean, standard deviation (over seeds,
  ddof = 1) and a 95% bootstrap interval of the mean (percentile method, 10,000 resamples);
  the fraction of seeds that solved the task where that applies; diverged runs are counted
  and left out of the statistics;
- **speed of learning**: the area under the learning curve, as the curve's mean height over
  the run (trapezoids between evaluations, divided by the steps they span), and the steps at
  which the evaluation score first reached the task's stated level;

then the reference controllers' scores, the throughput (training steps per second, evaluation
left out, and the ratio to DDPG's runs in the same grid), learning curves with shaded 95%
intervals, and a paragraph saying which method won and whether the thesis's headline (CAI
best, especially with Gaussian exploration) held.
"""

import argparse
import json
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.atomic import save_figure, write_text
from benchmarks.configs import TASKS

BOOTSTRAP_RESAMPLES = 10_000


def load_runs(results: Path) -> list[dict[str, Any]]:
    """Every saved run under ``results/runs`` (temporary files of runs in flight are skipped)."""
    return [json.loads(path.read_text()) for path in sorted((results / "runs").rglob("*.json"))]


def bootstrap_interval(values: np.ndarray, resamples: int = BOOTSTRAP_RESAMPLES, seed: int = 0) -> tuple[float, float]:
    """95% percentile-bootstrap interval of the mean of ``values``."""
    values = np.asarray(values, dtype=float)
    if len(values) == 1:
        return float(values[0]), float(values[0])
    rng = np.random.default_rng(seed)
    means = values[rng.integers(0, len(values), size=(resamples, len(values)))].mean(axis=1)
    low, high = np.percentile(means, [2.5, 97.5])
    return float(low), float(high)


def curve_area(curve: list[list[float]]) -> float:
    """The learning curve's mean height over the run: trapezoids between evaluations / steps spanned."""
    steps = np.array([point[0] for point in curve], dtype=float)
    scores = np.array([point[1] for point in curve], dtype=float)
    if len(curve) == 1:
        return float(scores[0])
    return float(np.sum((scores[1:] + scores[:-1]) / 2 * np.diff(steps)) / (steps[-1] - steps[0]))


def steps_to_level(curve: list[list[float]], level: float) -> int | None:
    """The first evaluation's step at which the score reached ``level``, or None."""
    for step, score, *_ in curve:
        if score >= level:
            return int(step)
    return None


def summarize_method(runs: list[dict[str, Any]], level: float) -> dict[str, Any]:
    """The numbers of one method on one task, over its seeds."""
    good = [run for run in runs if not run["failed"]]
    scores = np.array([run["final_score"] for run in good], dtype=float)
    areas = np.array([curve_area(run["curve"]) for run in good if run["curve"]], dtype=float)
    reached = [steps_to_level(run["curve"], level) for run in good]
    speeds = [run["steps_per_second"] for run in runs if run.get("steps_per_second")]
    summary: dict[str, Any] = {
        "seeds": len(runs),
        "failed": len(runs) - len(good),
        "solved": sum(bool(run["solved"]) for run in runs),
        "steps_per_second": float(np.median(speeds)) if speeds else None,
        "reached": sum(step is not None for step in reached),
        "steps_to_level": float(np.median([s for s in reached if s is not None])) if any(reached) else None,
    }
    if len(good):
        summary.update(
            mean=float(scores.mean()),
            std=float(scores.std(ddof=1)) if len(scores) > 1 else 0.0,
            interval=bootstrap_interval(scores),
            area=float(areas.mean()),
            area_std=float(areas.std(ddof=1)) if len(areas) > 1 else 0.0,
        )
    return summary


def _number(value: float | None, digits: int = 3) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def task_section(task: str, runs: list[dict[str, Any]], references: dict[str, float], figure: str | None) -> str:
    spec = TASKS[task]
    by_method: dict[str, list[dict]] = defaultdict(list)
    for run in runs:
        by_method[run["label"]].append(run)
    summaries = {label: summarize_method(group, spec.level) for label, group in sorted(by_method.items())}
    ranked = sorted(summaries, key=lambda label: -summaries[label].get("mean", -np.inf))
    steps = sorted({run["steps"] for run in runs})
    lines = [f"## {task}", "", f"Score: {spec.unit}; budget {', '.join(map(str, steps))} steps per run.", ""]
    if references:
        lines.append("Reference controllers: " + "; ".join(f"{name} {value:.3f}" for name, value in references.items()))
        lines.append("")

    solved_column = spec.solved_at is not None
    lines += ["### Final results", ""]
    header = "| method | seeds | mean | std | 95% interval |" + (" solved |" if solved_column else "") + " diverged |"
    lines += [header, "|" + "---|" * (header.count("|") - 1)]
    for label in ranked:
        s = summaries[label]
        interval = f"[{s['interval'][0]:.3f}, {s['interval'][1]:.3f}]" if "interval" in s else "–"
        solved = f" {s['solved']}/{s['seeds']} |" if solved_column else ""
        row = f"| {label} | {s['seeds']} | {_number(s.get('mean'))} | {_number(s.get('std'))} | {interval} |"
        lines.append(row + solved + f" {s['failed']} |")

    lines += ["", "### Speed of learning", ""]
    lines.append(
        f"Area: the learning curve's mean height over the run. Steps to level: the first evaluation at which "
        f"the score reached {spec.level:g} (median over the seeds that reached it)."
    )
    lines += ["", "| method | area (mean ± std) | seeds reaching the level | steps to the level |", "|---|---|---|---|"]
    for label in sorted(summaries, key=lambda label: -summaries[label].get("area", -np.inf)):
        s = summaries[label]
        area = f"{s['area']:.3f} ± {s['area_std']:.3f}" if "area" in s else "–"
        to_level = "–" if s["steps_to_level"] is None else f"{s['steps_to_level']:.0f}"
        lines.append(f"| {label} | {area} | {s['reached']}/{s['seeds'] - s['failed']} | {to_level} |")

    lines += ["", "### Throughput", ""]
    base = next((s["steps_per_second"] for label, s in summaries.items() if label == "DDPG"), None)
    lines += ["| method | training steps/s (median) | ratio to DDPG |", "|---|---|---|"]
    for label in sorted(summaries, key=lambda label: -(summaries[label]["steps_per_second"] or 0)):
        speed = summaries[label]["steps_per_second"]
        ratio = f"{speed / base:.2f}" if speed and base else "–"
        lines.append(f"| {label} | {_number(speed, 0)} | {ratio} |")
    if figure:
        lines += ["", f"![Learning curves on {task}]({figure})"]
    lines += ["", "### What it shows", "", verdict(summaries, ranked, spec.unit), ""]
    return "\n".join(lines)


def verdict(summaries: dict[str, dict[str, Any]], ranked: list[str], unit: str) -> str:
    """Which method won on the final score, and whether the thesis's headline held, with the numbers."""
    scored = [label for label in ranked if "mean" in summaries[label]]
    if not scored:
        return "Every run diverged: no method to rank."
    best = scored[0]
    top = summaries[best]
    text = [
        f"Best final score: **{best}**, {top['mean']:.3f} {unit} (95% interval {top['interval'][0]:.3f} to "
        f"{top['interval'][1]:.3f}, {top['seeds'] - top['failed']} seeds)."
    ]
    tied = [label for label in scored[1:] if summaries[label]["interval"][1] >= top["interval"][0]]
    if tied:
        text.append(
            f"Its interval overlaps those of {', '.join(tied[:4])}{' and others' if len(tied) > 4 else ''}, "
            "so the ranking among them is not settled by these seeds."
        )
    cai = [label for label in scored if label.split()[0] in ("CAI", "CAI-var")]
    if not cai:
        text.append("No CAI run in this grid: the thesis's headline is not tested here.")
    else:
        best_cai = cai[0]
        others = [label for label in scored if label.split()[0] not in ("CAI", "CAI-var")]
        if best_cai == best:
            text.append("The thesis's headline holds here: a CAI variant has the best mean final score.")
        else:
            rank = scored.index(best_cai) + 1
            text.append(
                f"The thesis's headline does not hold here: the best CAI variant, {best_cai}, ranks {rank} of "
                f"{len(scored)} ({summaries[best_cai]['mean']:.3f})."
            )
        thesis_only = [label for label in others if label.split()[0] not in ("DDPG", "TD3", "TQC")]
        if thesis_only and best_cai in scored[: scored.index(thesis_only[0]) + 1]:
            text.append(f"Among the thesis's four methods CAI is first ({best_cai} ahead of {thesis_only[0]}).")
        elif thesis_only:
            text.append(f"Among the thesis's four methods {thesis_only[0]} is ahead of CAI.")
        gaussian = [label for label in cai if "gaussian" in label]
        greedy = [label for label in cai if "epsilon_greedy" in label]
        if gaussian and greedy:
            g, e = summaries[gaussian[0]]["mean"], summaries[greedy[0]]["mean"]
            text.append(
                f"CAI with Gaussian exploration: best {gaussian[0]} {g:.3f}; with epsilon-greedy: best "
                f"{greedy[0]} {e:.3f}: {'Gaussian ahead, as the thesis says' if g > e else 'epsilon-greedy ahead'}."
            )
    return " ".join(text)


def draw_curves(task: str, runs: list[dict[str, Any]], out: Path) -> None:
    """Mean learning curve per method with a shaded 95% bootstrap interval at each evaluation."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    by_method: dict[str, list[dict]] = defaultdict(list)
    for run in runs:
        if run["curve"] and not run["failed"]:
            by_method[run["label"]].append(run)
    fig, ax = plt.subplots(figsize=(7.5, 4.5), dpi=110)
    for label, group in sorted(by_method.items()):
        length = min(len(run["curve"]) for run in group)
        steps = np.array([point[0] for point in group[0]["curve"][:length]])
        scores = np.array([[point[1] for point in run["curve"][:length]] for run in group])
        intervals = np.array([bootstrap_interval(scores[:, i], resamples=2000) for i in range(length)])
        ax.plot(steps, scores.mean(axis=0), label=label, linewidth=1.2)
        ax.fill_between(steps, intervals[:, 0], intervals[:, 1], alpha=0.15)
    ax.set_xlabel("training steps")
    ax.set_ylabel(TASKS[task].unit)
    ax.set_title(task)
    ax.legend(fontsize=6, ncol=2, loc="best")
    fig.tight_layout()
    save_figure(fig, out)
    plt.close(fig)


def build_report(results: Path, figures: bool = True) -> str:
    runs = load_runs(results)
    references_path = results / "references.json"
    references = json.loads(references_path.read_text()) if references_path.exists() else {}
    by_task: dict[str, list[dict]] = defaultdict(list)
    for run in runs:
        by_task[run["task"]].append(run)
    sessions = sorted({run["session"] for run in runs})
    failed = sum(bool(run["failed"]) for run in runs)
    lines = [
        "# Benchmark report",
        "",
        f"{len(runs)} runs ({failed} diverged) on {len(by_task)} tasks, from {len(sessions)} harness session(s); "
        "made by `python -m benchmarks.report` from the saved runs. Scores are the greedy policy's on separate "
        "evaluation episodes (seeds 10000 and up).",
        "",
    ]
    for task in [task for task in TASKS if task in by_task]:
        figure = None
        if figures:
            figure = f"figures/{task}.png"
            draw_curves(task, by_task[task], results / figure)
        lines.append(task_section(task, by_task[task], references.get(task, {}), figure))
    return "\n".join(lines) + "\n"


def write_report(results: Path, figures: bool = True) -> Path:
    """Write ``results/report.md`` (and the figures) atomically; returns its path."""
    text = build_report(results, figures)
    path = results / "report.md"
    write_text(path, text)
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", type=Path, help="a results folder written by benchmarks.harness")
    parser.add_argument("--no-figures", action="store_true")
    args = parser.parse_args()
    if not (args.results / "runs").is_dir():
        parser.exit(2, f"error: {args.results}/runs does not exist: run benchmarks.harness first\n")
    print(write_report(args.results, figures=not args.no_figures))


if __name__ == "__main__":
    main()
