"""The benchmark report, made from the saved runs alone: ``report.md`` and its figures.

    python -m benchmarks.report results/quick

Statistics come from rliable (``benchmarks.statistics``); mean ± std stay beside them.

- **All tasks together** (when every method has runs on every task with references; in a
  protocol's folder, over the tasks whose evaluation is complete, naming the others): final
  scores normalised between random (0) and the task's reference controller (1); IQM, median and
  mean with 95% stratified-bootstrap intervals; performance profiles.
- **The thesis's claims**, each a probability of improvement P(X > Y) with its interval and a
  verdict: CAI ahead of the other three methods, Gaussian exploration ahead of epsilon-greedy, the
  delayed versions ahead of the plain ones, and thesis mode against replay mode per method.

Per task:

- **final results**: the score at the end of training: mean and standard deviation (over
  seeds, ddof = 1), the mean's and the IQM's 95% intervals; the fraction of seeds that solved
  the task where that applies; diverged runs are counted and left out of these statistics;
- **speed of learning**: the area under the learning curve, as the curve's mean height over
  the run (trapezoids between evaluations, divided by the steps they span), and the steps and
  the training CPU-seconds at which the evaluation score first reached the task's stated level;
  which method gets there first in steps and which in CPU-seconds;

CPU-seconds come from the compute axis where ``RESULTS/compute.json`` has the task
(``benchmarks.compute``: each configuration's cost per step, all measured in one sitting, times
the steps), with the runs' own CPU-seconds beside them and how far the two agree; else from the
runs alone, which compare only between runs made at one machine speed;

then the reference controllers' scores, the throughput (training steps per second, evaluation
left out, and the ratio to DDPG's runs in the same grid), small multiples of the learning
curves against steps and CPU-seconds (``benchmarks.figures``), and a paragraph saying which
method won and whether the thesis's headline (CAI best) held.
"""

import argparse
import inspect
import json
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks import compute as compute_axis
from benchmarks import configs, statistics
from benchmarks import figures as draw
from benchmarks.atomic import write_text
from benchmarks.configs import BASELINES, GRIDS, TASKS, TUNING_EPISODES, ConfigError, grid_kind
from benchmarks.records import load_runs, runs_file

# The methods the thesis names as CAI's rivals, and its two variants with a remedy.
RIVALS = ("WF", "ADHDP", "IA")
DELAYED = (("ADHDP-delayed", "ADHDP"), ("IA-delayed", "IA"))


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


def cpu_seconds_to_level(curve: list[list[float]], level: float) -> float | None:
    """The training CPU-seconds at the first evaluation that reached ``level`` (None: never, or no CPU column)."""
    for point in curve:
        if point[1] >= level:
            return float(point[2]) if len(point) > 2 else None
    return None


def run_probe(run: dict[str, Any]) -> float | None:
    """The run's machine speed: the mean of its ``speed_probe`` timings (None: made before the probe)."""
    probes = run.get("probe_cpu_seconds")
    return float(np.mean(probes)) if probes else None


def machine_speed(runs: list[dict[str, Any]], spread: float = 1.5) -> str:
    """A paragraph on the machine's speed across the runs: CPU-seconds compare only at one speed."""
    probes = [probe for probe in map(run_probe, runs) if probe is not None]
    missing = len(runs) - len(probes)
    if not probes:
        return (
            "Machine speed: no run recorded `speed_probe` (all were made before it), so CPU-seconds from "
            "different sittings may differ with the machine's speed as well as with the method's work."
        )
    low, high = min(probes), max(probes)
    text = (
        f"Machine speed (`benchmarks.scoring.speed_probe`: the CPU-seconds of one fixed piece of work, "
        f"before and after each run): median {np.median(probes):.3f} s, from {low:.3f} to {high:.3f} over "
        f"{len(probes)} runs"
    )
    if missing:
        text += f"; {missing} runs were made before the probe"
    text += "."
    if high > spread * low:
        text += (
            f" The slowest run's machine was {high / low:.1f} times slower than the fastest's: CPU-seconds "
            "and steps/s compare two methods only where their probes (the throughput table) agree."
        )
    return text


def measured_over_model(run: dict[str, Any], seconds_per_step: float | None) -> float | None:
    """A run's measured training CPU-seconds divided by the compute axis's (its steps times the
    configuration's CPU-seconds per step, ``benchmarks.compute``): None without either."""
    if not seconds_per_step or not run.get("train_cpu_seconds") or run["failed"]:
        return None
    return float(run["train_cpu_seconds"]) / (run["steps"] * seconds_per_step)


def summarize_method(runs: list[dict[str, Any]], level: float, seconds_per_step: float | None = None) -> dict[str, Any]:
    """The numbers of one method on one task, over its seeds.

    :param runs: the method's runs on the task
    :param level: the task's level for the speed-of-learning figures
    :param seconds_per_step: the configuration's CPU-seconds per step on the compute axis
        (``benchmarks.compute``), or None when it was not measured
    """
    good = [run for run in runs if not run["failed"]]
    scores = np.array([run["final_score"] for run in good], dtype=float)
    areas = np.array([curve_area(run["curve"]) for run in good if run["curve"]], dtype=float)
    # Every seed counts in the time to the level: a diverged run, or one that never got there, as never (inf).
    reached = [None if run["failed"] else steps_to_level(run["curve"], level) for run in runs]
    cpu_reached = [
        np.inf if step is None else cpu_seconds_to_level(run["curve"], level)
        for run, step in zip(runs, reached, strict=True)
    ]
    cpu_reached = [seconds for seconds in cpu_reached if seconds is not None]  # a record without CPU-seconds
    speeds = [run["steps_per_second"] for run in runs if run.get("steps_per_second")]
    probes = [probe for probe in map(run_probe, runs) if probe is not None]
    ratios = [ratio for ratio in (measured_over_model(run, seconds_per_step) for run in runs) if ratio is not None]
    to_level = [np.inf if step is None else step for step in reached]
    summary: dict[str, Any] = {
        "seeds": len(runs),
        "failed": len(runs) - len(good),
        "solved": sum(bool(run["solved"]) for run in runs),
        "steps_per_second": float(np.median(speeds)) if speeds else None,
        "probe": float(np.median(probes)) if probes else None,
        "reached": sum(step is not None for step in reached),
        "steps_to_level": _finite_median(to_level),
        "cpu_to_level": _finite_median(cpu_reached),
        "axis_to_level": _finite_median(to_level) * seconds_per_step
        if _finite_median(to_level) is not None and seconds_per_step
        else None,
        "measured_over_model": float(np.median(ratios)) if ratios else None,
    }
    if len(good):
        estimates = statistics.task_estimates(scores)
        summary.update(
            mean=float(scores.mean()),
            std=float(scores.std(ddof=1)) if len(scores) > 1 else 0.0,
            interval=estimates["mean"][1:],
            iqm=estimates["iqm"],
            area=float(areas.mean()),
            area_std=float(areas.std(ddof=1)) if len(areas) > 1 else 0.0,
        )
    return summary


def _finite_median(values: list[float]) -> float | None:
    """The median over all seeds, a seed that never reached the level counting as infinite: None when
    there are none, or when half or more never reached it (the median is then never)."""
    if not values:
        return None
    median = float(np.median(values))
    return median if np.isfinite(median) else None


def _number(value: float | None, digits: int = 3) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def task_section(
    task: str,
    runs: list[dict[str, Any]],
    references: dict[str, float],
    figure: str | None,
    compute: dict[str, float] | None = None,
    progress: tuple[int, int] | None = None,
) -> str:
    """One task's part of the report; ``compute``: its configurations' CPU-seconds per step
    (``benchmarks.compute``), the compute axis, or None to use the runs' own CPU-seconds; ``progress``: a
    protocol's runs recorded on the task and the runs its evaluation has (``statistics.evaluation_progress``)."""
    spec = TASKS[task]
    compute = compute or {}
    by_method: dict[str, list[dict]] = defaultdict(list)
    for run in runs:
        by_method[run["label"]].append(run)
    summaries = {
        label: summarize_method(group, spec.level, compute.get(label)) for label, group in sorted(by_method.items())
    }
    on_axis = bool(compute)
    ranked = sorted(summaries, key=lambda label: -summaries[label].get("mean", -np.inf))
    steps = sorted({run["steps"] for run in runs})
    lines = [f"## {task}", "", f"Score: {spec.unit}; budget {', '.join(map(str, steps))} steps per run.", ""]
    if progress is not None and progress[0] < progress[1]:
        lines += [
            f"**Part-evaluated**: {progress[0]} of the evaluation's {progress[1]} runs are recorded. The tables and "
            "the best below are of those runs alone, and the task stays out of the aggregate until the rest are.",
            "",
        ]
    if references:
        lines.append("Reference controllers: " + "; ".join(f"{name} {value:.3f}" for name, value in references.items()))
        lines.append("")

    solved_column = spec.solved_at is not None
    lines += ["### Final results", ""]
    lines.append("Mean ± std over seeds; the intervals are 95% stratified-bootstrap intervals (rliable).")
    lines.append("")
    header = "| method | seeds | mean | std | mean's interval | IQM [interval] |"
    header += (" solved |" if solved_column else "") + " diverged |"
    lines += [header, "|" + "---|" * (header.count("|") - 1)]
    for label in ranked:
        s = summaries[label]
        interval = f"[{s['interval'][0]:.3f}, {s['interval'][1]:.3f}]" if "interval" in s else "–"
        iqm = f"{s['iqm'][0]:.3f} [{s['iqm'][1]:.3f}, {s['iqm'][2]:.3f}]" if "iqm" in s else "–"
        solved = f" {s['solved']}/{s['seeds']} |" if solved_column else ""
        row = f"| {label} | {s['seeds']} | {_number(s.get('mean'))} | {_number(s.get('std'))} | {interval} | {iqm} |"
        lines.append(row + solved + f" {s['failed']} |")

    lines += ["", "### Speed of learning", ""]
    text = (
        f"Area: the learning curve's mean height over the run. Steps and CPU-seconds to the level: the first "
        f"evaluation at which the score reached {spec.level:g}, the median over all seeds with a seed that "
        "never reached it (or diverged) counted as never, so '–' when half or more never did; "
        "CPU-seconds are the training process's, evaluations left out"
    )
    if on_axis:
        text += (
            ": on the compute axis, those steps times the configuration's CPU-seconds per step, all measured in "
            "one sitting (`benchmarks.compute`), and as the runs measured them, over sittings at different "
            "machine speeds"
        )
    lines.append(text + ".")
    header = "| method | area (mean ± std) | seeds reaching the level | steps to the level | CPU-seconds to the level |"
    header += " measured CPU-seconds to the level |" if on_axis else ""
    lines += ["", header, "|" + "---|" * (header.count("|") - 1)]
    for label in sorted(summaries, key=lambda label: -summaries[label].get("area", -np.inf)):
        s = summaries[label]
        area = f"{s['area']:.3f} ± {s['area_std']:.3f}" if "area" in s else "–"
        to_level = "–" if s["steps_to_level"] is None else f"{s['steps_to_level']:.0f}"
        seconds = [s["axis_to_level"], s["cpu_to_level"]] if on_axis else [s["cpu_to_level"]]
        row = f"| {label} | {area} | {s['reached']}/{s['seeds']} | {to_level} |"
        lines.append(row + "".join(f" {_number(value, 1)} |" for value in seconds))
    lines += ["", first_to_level(summaries, on_axis)]

    lines += ["", "### Throughput", ""]
    if on_axis:
        lines += [throughput_axis(summaries, compute), ""]
    base = next((s["steps_per_second"] for label, s in summaries.items() if label == "DDPG"), None)
    lines += [
        "| method | training steps/s (median) | ratio to DDPG | speed probe, CPU-seconds (median) |"
        + (" measured ÷ compute axis |" if on_axis else ""),
        "|---|---|---|---|" + ("---|" if on_axis else ""),
    ]
    for label in sorted(summaries, key=lambda label: -(summaries[label]["steps_per_second"] or 0)):
        speed = summaries[label]["steps_per_second"]
        ratio = f"{speed / base:.2f}" if speed and base else "–"
        row = f"| {label} | {_number(speed, 0)} | {ratio} | {_number(summaries[label]['probe'])} |"
        lines.append(row + (f" {_number(summaries[label]['measured_over_model'], 2)} |" if on_axis else ""))
    if figure:
        lines += ["", f"![Learning curves on {task}]({figure})"]
    lines += ["", "### What it shows", "", verdict(summaries, ranked, spec.unit), ""]
    return "\n".join(lines)


def throughput_axis(summaries: dict[str, dict[str, Any]], compute: dict[str, float]) -> str:
    """The compute axis's throughput table: steps per CPU-second of each configuration, measured in one sitting."""
    base = compute.get("DDPG")
    lines = [
        "The compute axis (`benchmarks.compute`, all configurations in turns in one sitting):",
        "",
        "| method | training steps per CPU-second | ratio to DDPG |",
        "|---|---|---|",
    ]
    for label in sorted((label for label in summaries if compute.get(label)), key=lambda label: compute[label]):
        ratio = f"{base / compute[label]:.2f}" if base else "–"
        lines.append(f"| {label} | {1 / compute[label]:.0f} | {ratio} |")
    missing = sorted(label for label in summaries if not compute.get(label))
    if missing:
        lines += ["", f"Not measured on the compute axis: {', '.join(missing)}."]
    lines += [
        "",
        "As the runs measured it, over sittings (the probe column gives each method's machine speed; "
        "measured ÷ compute axis is the runs' training CPU-seconds over their steps times the axis's cost):",
    ]
    return "\n".join(lines)


def first_to_level(summaries: dict[str, dict[str, Any]], on_axis: bool = False) -> str:
    """Which method reaches the level first in steps and which in CPU-seconds (medians over all seeds, one
    that never reached it counted as never, so a method most of whose seeds never got there is not first):
    on the compute axis when ``on_axis``, else the runs' own CPU-seconds."""
    parts = []
    cpu_key = "axis_to_level" if on_axis else "cpu_to_level"
    for key, unit, digits in (("steps_to_level", "steps", 0), (cpu_key, "CPU-seconds", 1)):
        reached = {label: s[key] for label, s in summaries.items() if s[key] is not None}
        if reached:
            first = min(reached, key=lambda label: reached[label])
            ties = sorted(label for label, value in reached.items() if value == reached[first] and label != first)
            tied = f" (tied with {', '.join(ties)})" if ties else ""
            parts.append(f"in {unit}, **{first}**{tied} ({reached[first]:.{digits}f})")
        else:
            parts.append(f"in {unit}, none" if key == "steps_to_level" else "in CPU-seconds, not recorded or none")
    return "First to the level: " + "; ".join(parts) + "."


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
        thesis_only = [label for label in others if label.split()[0] not in BASELINES]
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


def final_scores(runs: list[dict[str, Any]]) -> dict[str, dict[str, list[float | None]]]:
    """{label: {task: final scores by seed}}, None for a diverged run."""
    finals: dict[str, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    for run in sorted(runs, key=lambda run: run["seed"]):
        finals[run["label"]][run["task"]].append(None if run["failed"] else run["final_score"])
    return {label: dict(per_task) for label, per_task in finals.items()}


def _interval_text(estimate: tuple[float, float, float]) -> str:
    return f"{estimate[0]:.3f} [{estimate[1]:.3f}, {estimate[2]:.3f}]"


EXPLORATION_CLAIM = "Gaussian exploration better than ε-greedy"


def epsilon_schedule(runs: list[dict[str, Any]]) -> str:
    """How ε moved in the ε-greedy runs, read from their hyperparameters (the constructor's defaults
    where a file leaves a value out)."""
    from sb3_contcontrol.common.off_policy import ThesisOffPolicyAlgorithm

    defaults = inspect.signature(ThesisOffPolicyAlgorithm.__init__).parameters
    names = ("exploration_initial_eps", "exploration_final_eps", "exploration_fraction")
    schedules = sorted(
        {
            tuple(float((run.get("hyperparams") or {}).get(name, defaults[name].default)) for name in names)
            for run in runs
            if "epsilon_greedy" in run["label"]
        }
    )

    def text(initial: float, final: float, fraction: float) -> str:
        span = "the run" if fraction == 1 else f"the first {fraction:.0%} of the run"
        thesis = " (the thesis's schedule)" if (initial, final, fraction) == (1.0, 0.01, 1.0) else ""
        return f"from {initial:g} to {final:g} over {span}{thesis}"

    if len(schedules) == 1:
        return "ε decaying " + text(*schedules[0])
    return "ε decaying as their files set it (" + "; ".join(text(*schedule) for schedule in schedules) + ")"


def claim_rows(matrices: dict[str, np.ndarray]) -> list[dict[str, Any]]:
    """The thesis's claims as probabilities of improvement, one row for each pair of labels the grid has:
    ``claim``, ``x``, ``y``, ``probability`` (P(X > Y) with its interval), ``effect`` (the difference of the two
    rows' mean normalised scores), ``degenerate`` (an interval of no width), ``p`` (the permutation test's),
    ``adjusted`` (Holm's, across the rows with enough seeds) and ``verdict``. A row with fewer than
    ``statistics.MIN_VERDICT_SEEDS`` runs per task on either side gets no verdict and stays out of the family."""
    comparisons: list[tuple[str, str, str]] = []
    for rival in RIVALS:
        comparisons.append(("CAI best of the four", "CAI gaussian thesis", f"{rival} gaussian thesis"))
    methods = sorted({label.split()[0] for label in matrices if len(label.split()) == 3})
    exploration, modes = EXPLORATION_CLAIM, "thesis mode against replay mode (the project's question)"
    for method in methods:
        comparisons.append((exploration, f"{method} gaussian thesis", f"{method} epsilon_greedy thesis"))
    for delayed, plain in DELAYED:
        comparisons.append(("delayed better than plain", f"{delayed} gaussian thesis", f"{plain} gaussian thesis"))
    for method in methods:
        comparisons.append((modes, f"{method} gaussian thesis", f"{method} gaussian replay"))
    rows = []
    for claim, x, y in comparisons:
        if x in matrices and y in matrices:
            probability = statistics.probability_of_improvement(matrices[x], matrices[y])
            enough = min(len(matrices[x]), len(matrices[y])) >= statistics.MIN_VERDICT_SEEDS
            rows.append(
                {
                    "claim": claim, "x": x, "y": y, "probability": probability,
                    "effect": float(matrices[x].mean() - matrices[y].mean()),
                    "degenerate": statistics.degenerate(probability),
                    "p": statistics.permutation_p_value(matrices[x], matrices[y]) if enough else None,
                }
            )  # fmt: skip
    family = [row for row in rows if row["p"] is not None]
    adjusted, rejected = statistics.holm([row["p"] for row in family])
    for row, value, reject in zip(family, adjusted, rejected, strict=True):
        row["adjusted"] = value
        row["verdict"] = ("holds" if row["probability"][0] > 0.5 else "reversed") if reject else "not settled"
    for row in rows:
        if row["p"] is None:
            row["adjusted"] = None
            row["verdict"] = f"no verdict (fewer than {statistics.MIN_VERDICT_SEEDS} seeds)"
    return rows


def headline(
    estimates: dict[str, dict[str, tuple[float, float, float]]],
    per_task: dict[str, int],
    rows: list[dict[str, Any]],
    episodes: str,
    coverage: str = "",
) -> list[str]:
    """The report's first section: each row's aggregate IQM with its interval, best first, and how many of
    each claim's comparisons hold, are reversed, are not settled or get no verdict (the sections below have
    the definitions and each comparison).

    :param coverage: which tasks the aggregate is over, when not all of them (:func:`coverage_text`)
    """
    lines = [
        "## Headline",
        "",
        "Normalised final scores (0: the random policy, 1: the task's reference controller), interquartile mean "
        "over all runs and tasks with its 95% interval; the claims' verdicts after Holm's correction. The "
        f"sections below define each and give every comparison. {coverage}{episodes}",
        "",
        "| row | runs per task | IQM [interval] |",
        "|---|---|---|",
    ]
    for label in sorted(estimates, key=lambda label: -estimates[label]["iqm"][0]):
        lines.append(f"| {label} | {per_task[label]} | {_interval_text(estimates[label]['iqm'])} |")
    if rows:
        kinds = ("holds", "reversed", "not settled", "no verdict")
        lines += ["", "| claim | " + " | ".join(kinds) + " |", "|---|" + "---|" * len(kinds)]
        for claim in dict.fromkeys(row["claim"] for row in rows):
            verdicts = [row["verdict"].split(" (")[0] for row in rows if row["claim"] == claim]
            lines.append(f"| {claim} | " + " | ".join(str(verdicts.count(kind)) for kind in kinds) + " |")
    return [*lines, ""]


def _runs_text(runs: dict[str, int]) -> str:
    """How many runs per task the aggregate view takes of each label, the most common count first."""
    counts = Counter(runs.values())
    common = max(counts, key=lambda n: (counts[n], n))
    text = f"{common} runs per task and method (the first seeds)"
    others = sorted((n for n in counts if n != common), reverse=True)
    if others:
        text += ", except " + "; ".join(
            f"{n} for {', '.join(sorted(label for label in runs if runs[label] == n))}" for n in others
        )
    return text


def expected_evaluation(results: Path) -> dict[str, dict[str, int]] | None:
    """A protocol's complete evaluation, {task: {row: runs}}: each row chosen on a task
    (``RESULTS/chosen.json``) on every evaluation seed; None for a folder without a choice (a suite's)."""
    path = results / "chosen.json"
    if not path.exists():
        return None
    chosen = json.loads(path.read_text())
    return {task: dict.fromkeys(rows, len(configs.EVALUATION_SEEDS)) for task, rows in chosen.items()}


def coverage_text(
    finals: dict[str, dict[str, list[float | None]]],
    expected: dict[str, dict[str, int]] | None,
    tasks: list[str],
) -> str:
    """The tasks of an evaluation left out of the aggregate because their runs are not all recorded, with
    how many are (e.g. ``ThesisCartPole-v0 (31 of 160 runs)``); empty when none is."""
    if expected is None:
        return ""
    progress = statistics.evaluation_progress(finals, expected)
    partial = [
        f"{task} ({done} of {total} runs)" for task, (done, total) in sorted(progress.items()) if task not in tasks
    ]
    if not partial:
        return ""
    return (
        f"Over {', '.join(tasks)}, the tasks whose evaluation is complete; part-evaluated and left out until "
        f"their runs are all recorded: {', '.join(partial)}. "
    )


def across_tasks(
    runs: list[dict[str, Any]],
    references: dict[str, dict[str, float]],
    figures: Path | None,
    expected: dict[str, dict[str, int]] | None = None,
) -> list[str]:
    """The aggregate view and the thesis's claims (empty when no label covers every task).

    :param expected: a protocol's complete evaluation (:func:`expected_evaluation`): the aggregate is then
        over the tasks whose evaluation is complete, and the others are named
    """
    finals = final_scores(runs)
    matrices, tasks = statistics.score_matrices(finals, references, expected)
    if not matrices:
        return []
    per_task = {label: matrix.shape[0] for label, matrix in matrices.items()}
    estimates = statistics.aggregates(matrices)
    rows = claim_rows(matrices)
    coverage = coverage_text(finals, expected, tasks)
    lines = headline(estimates, per_task, rows, episodes_text(runs), coverage) + [
        "## All tasks together",
        "",
        f"{coverage}Final scores normalised per task between the random policy (0) and the reference controller (1: "
        f"{_upper_references(references, tasks)}) on {', '.join(tasks)}; {_runs_text(per_task)}. The floor is "
        f"{statistics.FLOOR:g}, the random policy's score: a diverged run and a run that ends below random both "
        "count 0. IQM: the mean of "
        f"the middle half of all runs x tasks; median: of the tasks' mean scores (rliable's definition). "
        f"Intervals: 95% stratified bootstrap over runs within tasks "
        f"(rliable, {statistics.REPS} replications).",
        "",
        "| method | runs per task | IQM [interval] | median [interval] | mean [interval] | mean ± std |",
        "|---|---|---|---|---|---|",
    ]
    for label in sorted(estimates, key=lambda label: -estimates[label]["iqm"][0]):
        e = estimates[label]
        spread = f"{matrices[label].mean():.3f} ± {matrices[label].std(ddof=1) if matrices[label].size > 1 else 0:.3f}"
        intervals = " | ".join(_interval_text(e[name]) for name in ("iqm", "median", "mean"))
        lines.append(f"| {label} | {per_task[label]} | {intervals} | {spread} |")
    if figures is not None:
        draw.aggregate(estimates, figures / "figures" / "aggregate.png")
        draw.profiles(matrices, figures / "figures" / "profiles.png")
        lines += ["", "![Aggregate scores](figures/aggregate.png)", "", "![Performance profiles](figures/profiles.png)"]
    lines += ["", "## The thesis's claims", ""]
    if not rows:
        lines += ["This grid has none of the pairs the claims compare.", ""]
        return lines
    family = sum(row["p"] is not None for row in rows)
    lines += [
        "P(X > Y): the probability that a run of X ends above a run of Y on a task, averaged over the tasks "
        "(rliable's probability of improvement), with its 95% interval; effect: X's mean normalised score "
        "minus Y's. p: a two-sided permutation test of P(X > Y) = 0.5 (the runs relabelled within each task, "
        f"{statistics.PERMUTATIONS} relabellings); Holm: the p-value after Holm's step-down correction across "
        f"the {family} claims of this report that have {statistics.MIN_VERDICT_SEEDS} seeds a side (family-wise "
        f"error rate {statistics.ALPHA:g}). Verdict: **holds** when the Holm-adjusted p is at most "
        f"{statistics.ALPHA:g} and P(X > Y) > 0.5, **reversed** when it is and P(X > Y) < 0.5, **not "
        "settled** otherwise; a pair with fewer seeds on a side gets no verdict. An interval marked "
        "*degenerate* has no width (every resample the same: complete separation, or ties), so read the "
        "effect and the p-value instead. For thesis against replay mode, *holds* means thesis mode ahead at "
        "the same number of steps.",
        "",
    ]
    if any(row["claim"] == EXPLORATION_CLAIM for row in rows) and not _protocol_rows(runs):
        lines += [
            f"The ε-greedy rows run each method's file with {epsilon_schedule(runs)} in place of the Gaussian σ; "
            "the other values in the file were tuned with Gaussian exploration, so this claim compares a tuned "
            "Gaussian setting with an untuned ε-greedy one.",
            "",
        ]
    lines += [
        "| claim | comparison | runs per task (X, Y) | P(X > Y) [interval] | effect | p | Holm | verdict |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        x, y = row["x"], row["y"]
        probability = _interval_text(row["probability"]) + (" *degenerate*" if row["degenerate"] else "")
        p_text = "–" if row["p"] is None else f"{row['p']:.4f}"
        holm_text = "–" if row["adjusted"] is None else f"{row['adjusted']:.4f}"
        lines.append(
            f"| {row['claim']} | {x} > {y} | {per_task[x]}, {per_task[y]} | {probability} | {row['effect']:+.3f} "
            f"| {p_text} | {holm_text} | {row['verdict']} |"
        )
    lines.append("")
    return lines


def _upper_references(references: dict[str, dict[str, float]], tasks: list[str]) -> str:
    """Which controller is each task's 1, e.g. ``planned pursuit on ThesisTracking-v0; linear (LQR) on ...``."""
    names: dict[str, list[str]] = defaultdict(list)
    for task in tasks:
        names[str(statistics.reference_name(references[task]))].append(task)
    return "; ".join(f"{name} on {' and '.join(on)}" for name, on in names.items())


def _protocol_rows(runs: list[dict[str, Any]]) -> bool:
    """Whether the runs are a protocol's (``benchmarks.protocols``), whose ε-greedy rows have grids of their own."""
    return bool(runs) and all(run.get("eval_seed") is not None for run in runs)


def axis_agreement(runs: list[dict[str, Any]], axis: dict[str, dict[str, float]], spread: float = 1.5) -> str:
    """How far the runs' own CPU-seconds agree with the compute axis: the range, over configurations, of
    the median ratio measured ÷ axis. On one machine speed, and with a constant cost per step, every
    configuration's ratio is the same; a wide range says the machine's slowdown between the runs'
    sittings and the axis's differed between configurations."""
    ratios: dict[tuple[str, str], list[float]] = defaultdict(list)
    for run in runs:
        ratio = measured_over_model(run, axis.get(run["task"], {}).get(run["label"]))
        if ratio is not None:
            ratios[(run["task"], run["label"])].append(ratio)
    if not ratios:
        return ""
    medians = {key: float(np.median(values)) for key, values in ratios.items()}
    low, high = min(medians, key=medians.get), max(medians, key=medians.get)
    text = (
        f" The runs' own CPU-seconds divided by the axis's, per configuration (median over seeds), range from "
        f"{medians[low]:.2f} ({low[1]} on {low[0]}) to {medians[high]:.2f} ({high[1]} on {high[0]}) over "
        f"{len(medians)} configurations"
    )
    if medians[high] > spread * medians[low]:
        text += (
            ": more than 1.5 times apart, so the machine's speed did not change alike for all configurations "
            "between the runs' sittings and the axis's, and CPU-seconds taken from different sittings would "
            "not compare"
        )
    return text + "."


def compute_paragraph(measurements: dict[str, Any], tasks: list[str], runs: list[dict[str, Any]] | None = None) -> str:
    """Where the report's CPU-seconds come from: the compute axis where it was measured, else the runs.

    :param measurements: ``compute.json`` as :func:`benchmarks.compute.read` returns it
    """
    axis = compute_axis.per_step(measurements)
    data = measurements["tasks"]
    measured = [task for task in tasks if axis.get(task)]
    protocol = protocol_name(runs or [])
    command = (
        f"python -m benchmarks.protocols {protocol} --stage compute"
        if protocol
        else "python -m benchmarks.compute --results RESULTS"
    )
    if not measured:
        return (
            f"Compute axis: not measured (`{command}`), so CPU-seconds are the runs' own, which compare only "
            "between runs made at one machine speed."
        )
    when = "; ".join(
        f"{task} {data[task]['date']}, probe {np.mean(data[task]['probe_cpu_seconds']):.3f} s" for task in measured
    )
    text = (
        "Compute axis: CPU-seconds in the learning curves, the level tables and the throughput tables are each "
        "configuration's training CPU-seconds per step, all measured in turns in one sitting per task "
        f"(`{command}`; {when}), times the steps; the runs' own CPU-seconds, made over "
        "sittings at different machine speeds, stay beside them."
    )
    missing = [task for task in tasks if task not in measured]
    if missing:
        text += f" Not measured for {', '.join(missing)}: there, the runs' own CPU-seconds."
    return text + axis_agreement(runs or [], axis)


def protocol_name(runs: list[dict[str, Any]]) -> str | None:
    """The protocol the runs are of (the folder of ``benchmarks/hyperparams`` their files are in; ``tuned`` when
    they are the shipped files, which that protocol's trials change), or None."""
    if not _protocol_rows(runs):
        return None
    names = {Path(run["config_file"]).parent.parent.name for run in runs if run.get("config_file")}
    if names == {"hyperparams"}:  # sb3_contcontrol/hyperparams/thesis/ or benchmarks/hyperparams/baselines/
        return "tuned"
    return names.pop() if len(names) == 1 else None


def episodes_text(runs: list[dict[str, Any]]) -> str:
    """Which episodes the scores are on: held-out ones for a protocol's runs, else the tuning studies' own."""
    if _protocol_rows(runs):
        seeds = sorted({run["eval_seed"] for run in runs})
        finals = sorted({run.get("final_episodes") or run.get("eval_episodes", 0) for run in runs})
        return (
            f"Scores are the greedy policy's on held-out episodes seeded from {', '.join(map(str, seeds))}, which no "
            f"tuning run ever saw ({' or '.join(map(str, finals))} episodes for a run's final score); the grids "
            f"scored their points on the tuning episodes, seeded from {TUNING_EPISODES}."
        )
    return (
        f"Scores are the greedy policy's on evaluation episodes seeded from {TUNING_EPISODES}: the same episodes the "
        "tuning studies scored their trials on, so a tuned row's score is not a held-out one "
        "(`python -m benchmarks.protocols` scores on held-out episodes)."
    )


def _edges(method: str, values: dict[str, Any]) -> list[str]:
    """The axes of a method's as-ran grid (``benchmarks.configs.GRIDS``) with three or more values on which
    ``values`` sits at the smallest or the largest: there the best may lie beyond the grid."""
    found = []
    for axis, points in GRIDS[grid_kind(method)].items():
        if len(points) >= 3 and values.get(axis) in (min(points), max(points)):
            found.append(f"{axis} {'largest' if values[axis] == max(points) else 'smallest'}")
    return found


def choice_section(results: Path) -> list[str]:
    """What each row's choice on the tuning seeds was (``RESULTS/chosen.json``, a protocol's folder): the
    chosen grid point or trial, its values and score on the tuning episodes, and for a grid the other
    points' scores and whether the choice is on the grid's edge. Empty without the file."""
    path = results / "chosen.json"
    if not path.exists():
        return []
    chosen = json.loads(path.read_text())
    lines = [
        "## The choice",
        "",
        "Each row's settings as chosen on the tuning seeds and the tuning episodes (`RESULTS/chosen.json`), "
        "before any evaluation run: a grid's best point (its mean score over the tuning seeds; a diverged "
        "point has none) or a study's best trial. *Edge*: an axis of three or more values on which the "
        "chosen point is the smallest or the largest, so that a better setting may lie beyond the grid.",
        "",
    ]
    for task in [task for task in TASKS if task in chosen]:
        grid = any("point" in entry for entry in chosen[task].values())
        lines += [f"### {task}", ""]
        if grid:
            lines += [
                "| row | point | values | tuning score | other points: best, worst | diverged points | edge |",
                "|---|---|---|---|---|---|---|",
            ]
        else:
            lines += ["| row | trial | values | tuning score | trials |", "|---|---|---|---|---|"]
        for row, entry in chosen[task].items():
            values = ", ".join(f"{name} {value:g}" if isinstance(value, float) else f"{name} {value}"
                               for name, value in entry["values"].items())  # fmt: skip
            if "point" in entry:
                means = entry["means"]
                others = [mean for name, mean in means.items() if name != entry["point"] and mean is not None]
                spread = f"{max(others):.3f}, {min(others):.3f}" if others else "–"
                diverged = sum(mean is None for mean in means.values())
                edge = "; ".join(_edges(row.split()[0], entry["values"])) or "–"
                lines.append(
                    f"| {row} | {entry['point']} | {values} | {_number(means[entry['point']])} | {spread} | "
                    f"{diverged} | {edge} |"
                )
            else:
                lines.append(
                    f"| {row} | {entry['trial']} | {values} | {_number(entry['tuning_score'])} | {entry['trials']} |"
                )
        lines.append("")
    return lines


def build_report(results: Path, figures: bool = True) -> str:
    runs = load_runs(results)
    references_path = results / "references.json"
    references = json.loads(references_path.read_text()) if references_path.exists() else {}
    by_task: dict[str, list[dict]] = defaultdict(list)
    for run in runs:
        by_task[run["task"]].append(run)
    sittings = sorted({run["sitting"] for run in runs})
    failed = sum(bool(run["failed"]) for run in runs)
    protocol = protocol_name(runs)
    lines = [
        "# Benchmark report" + (f": the {protocol} protocol" if protocol else ""),
        "",
        f"{len(runs)} runs ({failed} diverged) on {len(by_task)} tasks, from {len(sittings)} harness sitting(s); "
        "made by `python -m benchmarks.report` from the saved runs.",
        "",
        machine_speed(runs),
        "",
    ]
    measurements = compute_axis.read(results)
    axis = compute_axis.per_step(measurements)
    lines += [compute_paragraph(measurements, sorted(by_task), runs), ""]
    expected = expected_evaluation(results)
    across = across_tasks(runs, references, results if figures else None, expected)
    progress = statistics.evaluation_progress(final_scores(runs), expected or {})
    if not across:  # no headline to say it
        lines[2] += " " + episodes_text(runs)
    lines += across + choice_section(results)
    for task in [task for task in TASKS if task in by_task]:
        figure = None
        if figures:
            figure = f"figures/{task}.png"
            draw.learning_curves(task, by_task[task], results / figure, axis.get(task))
        lines.append(
            task_section(task, by_task[task], references.get(task, {}), figure, axis.get(task), progress.get(task))
        )
    return "\n".join(lines) + "\n"


def write_report(results: Path, figures: bool = True) -> Path:
    """Write ``results/report.md`` (and the figures) atomically; returns its path."""
    text = build_report(results, figures)
    path = results / "report.md"
    write_text(path, text)
    return path


def section(report: str, heading: str) -> str:
    """The body of the report's section ``## heading`` (up to the next heading of that level or above),
    without its figures, for a page that quotes it.

    :raises ConfigError: when the report has no such section
    """
    lines = report.splitlines()
    starts = [
        number for number, line in enumerate(lines) if line.lstrip("#").strip() == heading and line.startswith("#")
    ]
    if not starts:
        headings = [line.lstrip("#").strip() for line in lines if line.startswith("## ")]
        raise ConfigError(f"section={heading!r}: not in the report; its sections are {headings}")
    level = len(lines[starts[0]]) - len(lines[starts[0]].lstrip("#"))
    body = []
    for line in lines[starts[0] + 1 :]:
        if line.startswith("#") and len(line) - len(line.lstrip("#")) <= level:
            break
        if not line.startswith("!["):
            body.append(line)
    return "\n".join(body).strip() + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", type=Path, help="a results folder written by benchmarks.harness")
    parser.add_argument("--no-figures", action="store_true")
    parser.add_argument(
        "--section", help="print this section of the folder's report.md as it stands (no new report is made)"
    )
    args = parser.parse_args(argv)
    if args.section is not None:
        try:
            print(section((args.results / "report.md").read_text(), args.section), end="")
        except (OSError, ConfigError) as error:
            parser.exit(2, f"error: {error}\n")
        return
    if not (runs_file(args.results).exists() or (args.results / "runs").is_dir()):
        parser.exit(2, f"error: {runs_file(args.results)} does not exist: run benchmarks.harness first\n")
    print(write_report(args.results, figures=not args.no_figures))


if __name__ == "__main__":
    main()
