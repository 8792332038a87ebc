"""The fair benchmark's headline: both protocols (``benchmarks.protocols``) side by side, from their saved
evaluation runs alone.

    python -m benchmarks.comparison                       # writes benchmarks/results/report.md and its figure
    python -m benchmarks.comparison --section Headline    # print a section of it, as README quotes it

Each protocol's own report (``python -m benchmarks.report benchmarks/results/PROTOCOL``) has every table
per task and the learning curves; this page puts the two together:

- **Headline**: each row's aggregate IQM of the normalised final scores with its 95% interval, one
  column per protocol, and the count of each claim's verdicts per protocol;
- **The thesis's claims**: every comparison with its protocol, each protocol's claims corrected with
  Holm's method as one family (``benchmarks.report.claim_rows``, the same numbers as the protocol's own
  report);
- **Targets against TD3**: on each task, the best thesis-mode row beside TD3 of the same protocol, at
  equal steps (the final scores) and at equal CPU-seconds (:func:`scores_at_cpu`).

The figures put the protocols' aggregate IQMs and their performance profiles side by side
(``benchmarks.figures.aggregate_protocols``, ``profiles_protocols``); each protocol's learning curves against
steps and CPU-seconds are in its own report.
"""

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks import compute as compute_axis
from benchmarks import figures as draw
from benchmarks import report, statistics
from benchmarks.atomic import write_text
from benchmarks.configs import THESIS_TASKS, ConfigError
from benchmarks.records import load_runs

RESULTS = Path(__file__).parent / "results"
PROTOCOLS = ("as-ran", "tuned")
TARGET_BASELINE, TARGET_PROTOCOL, TARGET_MARGIN = "TD3", "tuned", 0.10
VERDICTS = ("holds", "reversed", "not settled", "no verdict")


def protocol_view(results: Path) -> dict[str, Any] | None:
    """One protocol's evaluation, as the comparison reads it: its runs, references, normalised score
    matrices (``statistics.score_matrices``), aggregates and claims, over the tasks whose evaluation is
    complete; ``partial`` holds the part-evaluated tasks' runs recorded and planned, ``pending`` the protocol's
    tasks (``configs.THESIS_TASKS``) with no row chosen yet. None before any evaluation run with references is
    recorded."""
    runs = [run for run in load_runs(results) if run.get("eval_seed") is not None]
    path = results / "references.json"
    if not runs or not path.exists():
        return None
    references = json.loads(path.read_text())
    finals = report.final_scores(runs)
    expected = report.expected_evaluation(results)
    matrices, tasks = statistics.score_matrices(finals, references, expected)
    if not matrices:
        return None
    progress = statistics.evaluation_progress(finals, expected or {})
    return {
        "results": results,
        "runs": runs,
        "references": references,
        "tasks": tasks,
        "partial": {task: count for task, count in sorted(progress.items()) if task not in tasks},
        "pending": [task for task in THESIS_TASKS if task not in tasks and task not in progress],
        "matrices": matrices,
        "per_task": {label: matrix.shape[0] for label, matrix in matrices.items()},
        "estimates": statistics.aggregates(matrices),
        "claims": report.claim_rows(matrices),
        "compute": compute_axis.per_step(compute_axis.read(results)),
    }


def _cell(view: dict[str, Any] | None, label: str) -> str:
    if view is None or label not in view["estimates"]:
        return "–"
    return f"{report._interval_text(view['estimates'][label]['iqm'])} ({view['per_task'][label]})"


def headline(views: dict[str, dict[str, Any] | None]) -> list[str]:
    """The first section: a row per label, a column per protocol, then each claim's verdicts per protocol."""
    present = {name: view for name, view in views.items() if view is not None}
    lines = ["## Headline", ""]
    if not present:
        commands = "; ".join(f"`python -m benchmarks.protocols {name} --jobs 2`" for name in views)
        return [*lines, f"No protocol has evaluation runs yet ({commands}).", ""]
    covered = "; ".join(f"{name}: {', '.join(view['tasks'])}" for name, view in present.items())
    partial = "; ".join(
        f"{name}: " + ", ".join(f"{task} ({done} of {total} runs)" for task, (done, total) in view["partial"].items())
        for name, view in present.items()
        if view["partial"]
    )
    missing = [f"{name}: {', '.join(view['pending'])}" for name, view in present.items() if view["pending"]]
    missing += [f"{name}: every task" for name, view in views.items() if view is None]
    lines.append(
        "Normalised final scores (0: the random policy, 1: the task's best controller), interquartile mean over "
        "the runs of every task with its 95% interval and, in brackets, the runs per task; the claims' "
        f"verdicts after Holm's correction within each protocol. Tasks evaluated: {covered}."
        + (
            f" Part-evaluated, and left out of the aggregate until their runs are all recorded: {partial}."
            if partial
            else ""
        )
        + (f" Not yet evaluated: {'; '.join(missing)}." if missing else "")
        + " "
        + report.episodes_text(next(iter(present.values()))["runs"])
    )
    order = list(present)
    labels: list[str] = []
    for name in reversed(order):  # the last protocol's ranking first (tuned, when it is there)
        view = present[name]
        for label in sorted(view["estimates"], key=lambda label: -view["estimates"][label]["iqm"][0]):
            if label not in labels:
                labels.append(label)
    lines += ["", "| row | " + " | ".join(f"{name}: IQM [interval] (runs)" for name in order) + " |"]
    lines.append("|---|" + "---|" * len(order))
    for label in labels:
        lines.append(f"| {label} | " + " | ".join(_cell(present[name], label) for name in order) + " |")
    lines += ["", "| claim | protocol | " + " | ".join(VERDICTS) + " |", "|---|---|" + "---|" * len(VERDICTS)]
    claims = [claim for view in present.values() for claim in dict.fromkeys(row["claim"] for row in view["claims"])]
    for claim in dict.fromkeys(claims):
        for name in order:
            verdicts = [row["verdict"].split(" (")[0] for row in present[name]["claims"] if row["claim"] == claim]
            if verdicts:
                counts = " | ".join(str(verdicts.count(kind)) for kind in VERDICTS)
                lines.append(f"| {claim} | {name} | {counts} |")
    return [*lines, ""]


def claims_section(views: dict[str, dict[str, Any] | None]) -> list[str]:
    """Every comparison of every protocol: P(X > Y), its effect, the permutation test's p and Holm's."""
    lines = [
        "## The thesis's claims",
        "",
        "As in each protocol's own report (its section of the same name defines every column): P(X > Y) with "
        "its 95% interval, X's mean normalised score minus Y's, the permutation test's p and Holm's adjusted p "
        f"with one family per protocol (family-wise error rate {statistics.ALPHA:g}); a row with fewer than "
        f"{statistics.MIN_VERDICT_SEEDS} seeds a side gets no verdict. An interval marked *degenerate* has no "
        "width: read the effect and p instead. Thesis mode against replay mode is not in either protocol: "
        "replay mode is not the thesis's, and the equal-budget protocol does not tune it.",
        "",
        "| protocol | claim | comparison | P(X > Y) [interval] | effect | p | Holm | verdict |",
        "|---|---|---|---|---|---|---|---|",
    ]
    if not any(view and view["claims"] for view in views.values()):
        return [*lines[:4], "No protocol has evaluated a pair the claims compare yet.", ""]
    for name, view in views.items():
        for row in view["claims"] if view else []:
            probability = report._interval_text(row["probability"]) + (" *degenerate*" if row["degenerate"] else "")
            p_text = "–" if row["p"] is None else f"{row['p']:.4f}"
            holm_text = "–" if row["adjusted"] is None else f"{row['adjusted']:.4f}"
            lines.append(
                f"| {name} | {row['claim']} | {row['x']} > {row['y']} | {probability} | {row['effect']:+.3f} | "
                f"{p_text} | {holm_text} | {row['verdict']} |"
            )
    return [*lines, ""]


def run_cpu(run: dict[str, Any], per_step: float | None) -> list[tuple[float, float]]:
    """A run's learning curve as (training CPU-seconds, score): on the compute axis when ``per_step`` is
    given (the step times it), else the run's own CPU-seconds; empty for a diverged run or one without them."""
    if run["failed"] or not run.get("curve"):
        return []
    if per_step:
        return [(point[0] * per_step, point[1]) for point in run["curve"]]
    return [(point[2], point[1]) for point in run["curve"] if len(point) > 2]


def total_cpu(run: dict[str, Any], per_step: float | None) -> float | None:
    """A run's training CPU-seconds over its whole budget (None: diverged, or not recorded)."""
    if run["failed"]:
        return None
    if per_step:
        return run["steps"] * per_step
    return run.get("train_cpu_seconds")


def scores_at_cpu(runs: list[dict[str, Any]], seconds: float, per_step: float | None) -> list[float | None]:
    """Each run's score after ``seconds`` of training CPU: its final score when its whole run fits in them,
    else its last evaluation within them; None for a diverged run or one with no evaluation that early (both
    count as the floor when normalised)."""
    scores: list[float | None] = []
    for run in runs:
        total = total_cpu(run, per_step)
        if total is not None and total <= seconds:
            scores.append(run["final_score"])
            continue
        within = [score for cpu, score in run_cpu(run, per_step) if cpu <= seconds]
        scores.append(within[-1] if within else None)
    return scores


def _iqm(scores: np.ndarray) -> tuple[float, float, float]:
    return statistics.task_estimates(scores)["iqm"]


def target_rows(view: dict[str, Any], baseline: str = TARGET_BASELINE) -> list[dict[str, Any]]:
    """Per task, the best thesis-mode row (the highest IQM of its normalised final scores on the evaluation
    seeds) against ``baseline``: at equal steps (both rows' final scores), and at equal CPU-seconds (the
    cheaper row's median training CPU-seconds over its seeds, the dearer row's scores at that point,
    :func:`scores_at_cpu`). Tasks without the baseline or a thesis-mode row are left out."""
    found = []
    for task in view["tasks"]:
        references = view["references"][task]
        runs: dict[str, list[dict[str, Any]]] = {}
        for run in sorted(view["runs"], key=lambda run: run["seed"]):
            if run["task"] == task:
                runs.setdefault(run["label"], []).append(run)
        thesis = [label for label in runs if label.endswith(" thesis")]
        if baseline not in runs or not thesis:
            continue
        finals = {
            label: statistics.floored([None if r["failed"] else r["final_score"] for r in runs[label]], references)
            for label in [*thesis, baseline]
        }
        best = max(thesis, key=lambda label: _iqm(finals[label])[0])
        axis = view["compute"].get(task, {})
        totals = {}
        for label in (best, baseline):
            spent = [total_cpu(run, axis.get(label)) for run in runs[label]]
            spent = [seconds for seconds in spent if seconds is not None]
            totals[label] = float(np.median(spent)) if spent else None
        row: dict[str, Any] = {
            "task": task, "best": best, "baseline": baseline,
            "best_iqm": _iqm(finals[best]), "baseline_iqm": _iqm(finals[baseline]),
            "cpu": None, "on_axis": bool(axis.get(best) and axis.get(baseline)),
            "diverged": {label: sum(bool(run["failed"]) for run in runs[label]) for label in (best, baseline)},
            "seeds": {label: len(runs[label]) for label in (best, baseline)},
            "late_change": {label: late_change(runs[label], references) for label in (best, baseline)},
        }  # fmt: skip
        if None not in totals.values():
            seconds = min(totals.values())
            row["cpu"] = seconds
            at = {
                label: statistics.floored(scores_at_cpu(runs[label], seconds, axis.get(label)), references)
                for label in (best, baseline)
            }
            row["best_at_cpu"], row["baseline_at_cpu"] = _iqm(at[best]), _iqm(at[baseline])
            row["cheaper"] = min(totals, key=totals.get)
        found.append(row)
    return found


def late_change(runs: list[dict[str, Any]], references: dict[str, float], share: float = 0.8) -> float | None:
    """How much a row was still learning at the end: the median over its runs (diverged ones left out) of the
    normalised final score minus the normalised score of the last evaluation at or before ``share`` of the
    budget; None without such runs."""
    changes = []
    for run in runs:
        earlier = [point[1] for point in run.get("curve") or [] if point[0] <= share * run["steps"]]
        if run["failed"] or not earlier:
            continue
        final, before = statistics.floored([run["final_score"], earlier[-1]], references)
        changes.append(final - before)
    return float(np.median(changes)) if changes else None


def _ratio_text(best: float, base: float) -> str:
    if base <= 0:
        return "–"
    ratio = best / base
    return f"{ratio:.2f} ({'+' if ratio >= 1 else '−'}{abs(ratio - 1) * 100:.0f}%)"


def targets_section(views: dict[str, dict[str, Any] | None]) -> list[str]:
    """The project's targets: under the equal-budget protocol, the best thesis-mode row within 10% of TD3's
    normalised IQM on each task at equal steps, and ahead of it at equal CPU-seconds."""
    lines = [
        f"## Targets against {TARGET_BASELINE}",
        "",
        f"The project's targets, measured on the {TARGET_PROTOCOL} protocol: on each task, the best thesis-mode "
        f"row within {TARGET_MARGIN:.0%} of {TARGET_BASELINE}'s IQM of normalised final scores at equal steps, "
        f"and ahead of it at equal CPU-seconds. The best row is the one with the highest IQM on the evaluation "
        "seeds, a choice among the thesis-mode rows that favours them. Equal CPU-seconds: the cheaper row's "
        "median training CPU-seconds over its seeds; there the cheaper row has its final scores, and each "
        "run of the dearer row its last evaluation made within them (a run with none that early counts as "
        "the floor, 0). CPU-seconds are the runs' own unless the protocol's folder has a compute axis "
        "(`RESULTS/compute.json`, each row's cost a step measured in one sitting). What "
        "the runs show of a miss: the diverged runs of each side, and the last fifth, the median over a row's "
        "runs of its normalised final score minus its score at 80% of the budget (well above 0: still learning "
        "when the budget ended). The "
        "other protocol's rows are shown for comparison and count for no target.",
        "",
        "| protocol | task | best thesis-mode row | its IQM | "
        f"{TARGET_BASELINE} IQM | ratio | within {TARGET_MARGIN:.0%} | CPU-seconds | best row there | "
        f"{TARGET_BASELINE} there | ahead (by) | diverged (best, {TARGET_BASELINE}) | last fifth (best, "
        f"{TARGET_BASELINE}) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    measured = False
    for name, view in views.items():
        for row in target_rows(view) if view else []:
            measured = True
            best, base = row["best_iqm"][0], row["baseline_iqm"][0]
            within = "yes" if best >= (1 - TARGET_MARGIN) * base else "no"
            cells = [name, row["task"], row["best"], report._interval_text(row["best_iqm"]),
                     report._interval_text(row["baseline_iqm"]), _ratio_text(best, base), within]  # fmt: skip
            if row["cpu"] is None:
                cells += ["–", "–", "–", "–"]
            else:
                lead = row["best_at_cpu"][0] - row["baseline_at_cpu"][0]
                ahead = f"{'yes' if lead > 0 else 'no'} ({lead:+.3f})"
                cells += [
                    f"{row['cpu']:.0f} ({row['cheaper']}'s budget)",
                    report._interval_text(row["best_at_cpu"]),
                    report._interval_text(row["baseline_at_cpu"]),
                    ahead,
                ]
            diverged, seeds, late = row["diverged"], row["seeds"], row["late_change"]
            cells.append(", ".join(f"{diverged[label]}/{seeds[label]}" for label in (row["best"], row["baseline"])))
            cells.append(
                ", ".join(
                    "–" if late[label] is None else f"{late[label]:+.3f}" for label in (row["best"], row["baseline"])
                )
            )
            lines.append("| " + " | ".join(cells) + " |")
    if not measured:
        lines = lines[:4] + [f"No protocol has evaluated {TARGET_BASELINE} beside a thesis-mode row yet.", ""]
    return [*lines, ""]


def build(views: dict[str, dict[str, Any] | None], figures: Path | None = None) -> str:
    """The comparison page; ``figures``: the folder to draw its figure into (None: none)."""
    lines = [
        "# The fair benchmark: both protocols",
        "",
        "Made by `python -m benchmarks.comparison` from the protocols' saved evaluation runs; each protocol's "
        "own report has the per-task tables and the learning curves against steps and CPU-seconds: "
        + "; ".join(f"[{name}]({name}/report.md)" for name in views)
        + ".",
        "",
    ]
    lines += headline(views)
    present = {name: view["estimates"] for name, view in views.items() if view is not None}
    if figures is not None and present:
        draw.aggregate_protocols(present, figures / "figures" / "protocols.png")
        matrices = {name: view["matrices"] for name, view in views.items() if view is not None}
        draw.profiles_protocols(matrices, figures / "figures" / "profiles.png")
        lines += [
            "![Aggregate IQM under each protocol](figures/protocols.png)",
            "",
            "![Performance profiles under each protocol](figures/profiles.png)",
            "",
        ]
    lines += claims_section(views) + targets_section(views)
    return "\n".join(lines)


def views_of(results: Path, protocols: tuple[str, ...] = PROTOCOLS) -> dict[str, dict[str, Any] | None]:
    return {name: protocol_view(results / name) for name in protocols}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", type=Path, default=RESULTS, help="the folder holding a folder per protocol")
    parser.add_argument("--no-figures", action="store_true")
    parser.add_argument("--section", help="print this section of RESULTS/report.md as it stands (no new page is made)")
    args = parser.parse_args(argv)
    path = args.results / "report.md"
    if args.section is not None:
        try:
            print(report.section(path.read_text(), args.section), end="")
        except (OSError, ConfigError) as error:
            parser.exit(2, f"error: {error}\n")
        return
    text = build(views_of(args.results), None if args.no_figures else args.results)
    write_text(path, text + "\n")
    print(path)


if __name__ == "__main__":
    main()
