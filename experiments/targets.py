"""The learning targets of the tuning issue, against the runs of the shipped settings.

    python -m experiments.targets                       # the table, from the runs on file
    python -m experiments.targets --missing             # the benchmarks.learning commands still to run
    python -m experiments.targets --methods CAI CAI-var # the rows of some variants (the docs' pages)
    python -m experiments.targets --matrix              # a variant a row, a task a column (the README)
    python -m experiments.targets --value-scales        # each shipped thesis-mode entry's value scale (the README)

Reads ``experiments/results/tuned-thesis-mode.jsonl`` (written by ``python -m benchmarks.learning
--methods M --tasks T --seeds 10 --steps 100000 --out ...``) and keeps, for every variant and
thesis task, only the runs whose settings are the shipped file's entry as it is now (a run of
settings since replaced does not count) on the evaluation seeds 0-9. Each row gives the mean ±
std of the final greedy scores, how many seeds end worse than the random policy (scored on the
same 10 evaluation episodes) or diverged, the solved seeds on the cart pole, and the targets:

- every variant: worse than random on at most 1 of 10 seeds;
- tracking: CAI >= -0.25, every other variant >= -1.0 (mean reward per step);
- tracking with the obstacle: CAI >= -1.0, every variant better than greedy pursuit;
- cart pole: CAI and CAI-var solve >= 9/10 seeds, every other variant >= 5/10.
"""

import argparse
import functools
import json
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.configs import THESIS_METHODS, THESIS_TASKS
from benchmarks.learning import key, load, planned_key
from benchmarks.scoring import CART_POLE_TASKS, evaluate, reference_policies

RUNS = Path(__file__).parent / "results" / "tuned-thesis-mode.jsonl"
SEEDS = range(10)
STEPS = 100_000


@functools.cache
def references() -> dict[str, dict[str, float]]:
    """Each task's reference controllers, scored on the evaluation episodes the runs are scored on;
    on the obstacle task also detour pursuit, which knows the wall (a scale for the targets, not one).
    Scored once a process (the controllers and the episodes are fixed)."""
    import gymnasium as gym

    from sb3_contcontrol.envs import DetourPursuitPolicy

    refs = {
        task: {name: float(evaluate(policy, task).mean()) for name, policy in reference_policies(task).items()}
        for task in THESIS_TASKS
    }
    for task in THESIS_TASKS:
        if getattr(gym.make(task).unwrapped, "obstacle", None) is not None:
            refs[task]["detour pursuit"] = float(evaluate(DetourPursuitPolicy(gym.make(task)), task).mean())
    return refs


def _same_value(value: Any) -> Any:
    """A setting as a number where it is one: ``"lin_0.006670"`` and ``"lin_0.00667"`` are one schedule."""
    if isinstance(value, str) and value.startswith("lin_"):
        return ("lin", float(value[4:]))
    if isinstance(value, dict):
        return {name: _same_value(item) for name, item in value.items()}
    return value


def _identity(record_key: tuple) -> tuple:
    *head, overrides, settings, threads = record_key
    return (*head, overrides, json.dumps(_same_value(json.loads(settings)), sort_keys=True), threads)


def shipped_runs(records: list[dict], method: str, task: str) -> list[dict]:
    """The runs of the method's shipped entry for the task, one per evaluation seed found."""
    by_identity = {_identity(key(r)): r for r in records}
    runs = []
    for seed in SEEDS:
        record = by_identity.get(_identity(planned_key(method, task, seed, STEPS, "thesis", None)))
        if record is not None:
            runs.append(record)
    return runs


def verdict(method: str, task: str, runs: list[dict], refs: dict[str, float]) -> tuple[str, str, str, str]:
    """The row's figures: score, worse than random, solved, and whether the targets are met."""
    finished = [r for r in runs if not r.get("failed")]
    scores = np.array([r["final_score"] for r in finished])
    bad = (len(runs) - len(finished)) + int(np.sum(scores < refs["random"]))
    unit = "steps" if task in CART_POLE_TASKS else "per step"
    score = f"{scores.mean():.3f} ± {scores.std(ddof=1) if len(scores) > 1 else 0.0:.3f} {unit}" if finished else "-"
    solved = ""
    met = [bad <= 1]
    if task in CART_POLE_TASKS:
        n_solved = sum(r["solved"] for r in runs)
        solved = f"{n_solved}/{len(runs)}"
        met.append(n_solved >= (9 if method in ("CAI", "CAI-var") else 5) * len(runs) / 10)
    elif task == "ThesisTracking-v0":
        met.append(bool(finished) and scores.mean() >= (-0.25 if method == "CAI" else -1.0))
    else:
        met.append(bool(finished) and scores.mean() > refs["greedy pursuit"])
        if method == "CAI":
            met.append(bool(finished) and scores.mean() >= -1.0)
    complete = len(runs) == len(SEEDS)
    status = ("met" if all(met) else "not met") + ("" if complete else f" (only {len(runs)} seeds)")
    return score, f"{bad}/{len(runs)}", solved, status


# The head of the tables with a variant a row and a thesis task a column (--matrix, --value-scales).
VARIANT_BY_TASK = ["| variant | " + " | ".join(THESIS_TASKS) + " |", "| --- |" + " --- |" * len(THESIS_TASKS)]


def matrix_cell(task: str, runs: list[dict], verdict_row: tuple[str, str, str, str]) -> str:
    """One task's figures for one variant, in a cell: the mean final score (and the solved seeds on the cart
    pole), the seeds worse than random when there are any, and the verdict."""
    _, bad, solved, status = verdict_row
    finished = [r["final_score"] for r in runs if not r.get("failed")]
    mean = float(np.mean(finished)) if finished else float("nan")
    figure = f"{solved} solved, mean {mean:.0f} steps" if task in CART_POLE_TASKS else f"{mean:.3f} a step"
    worse = "" if bad.startswith("0/") else f", {bad} worse than random"
    return f"{figure}{worse}: {status}"


def value_scales() -> list[str]:
    """The value scale of each variant's shipped thesis-mode entry for each thesis task, as a table: its
    ``reward_scale`` (1 when the entry sets none), its ``normalize`` (VecNormalize) if any, and the
    cart pole's reward when the entry chooses one (``env_kwargs``' ``reward_mode``)."""
    from benchmarks.configs import config_path
    from sb3_contcontrol.zoo.config import load_yaml

    lines = list(VARIANT_BY_TASK)
    for method in THESIS_METHODS:
        entries = load_yaml(config_path(method, "thesis"))
        cells = []
        for task in THESIS_TASKS:
            entry = entries[task]
            cell = f"{float(entry.get('reward_scale') or 1.0):g}"
            if entry.get("normalize"):
                cell += f", normalize {entry['normalize']}"
            if (entry.get("env_kwargs") or {}).get("reward_mode"):
                cell += f", {entry['env_kwargs']['reward_mode']} reward"
            cells.append(cell)
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    return lines


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=Path, default=RUNS)
    parser.add_argument("--missing", action="store_true", help="print the commands for the runs not on file")
    parser.add_argument("--methods", nargs="+", default=list(THESIS_METHODS), choices=list(THESIS_METHODS))
    parser.add_argument("--matrix", action="store_true", help="a variant a row and a task a column")
    parser.add_argument("--value-scales", action="store_true", help="the shipped thesis-mode entries' value scales")
    args = parser.parse_args(argv)
    if args.value_scales:
        print("\n".join(value_scales()))
        return
    records = load(args.runs)
    if args.missing:
        for task in THESIS_TASKS:
            for method in args.methods:
                if len(shipped_runs(records, method, task)) < len(SEEDS):
                    print(
                        f"python -m benchmarks.learning --methods {method} --tasks {task} --seeds 10 "
                        f"--steps {STEPS} --jobs 1 --out {args.runs}"
                    )
        return
    refs = references()
    if args.matrix:
        print("\n".join(VARIANT_BY_TASK))
        for method in args.methods:
            cells = []
            for task in THESIS_TASKS:
                runs = shipped_runs(records, method, task)
                cells.append(matrix_cell(task, runs, verdict(method, task, runs, refs[task])) if runs else "not run")
            print(f"| {method} | " + " | ".join(cells) + " |")
        return
    print("| task | variant | final score, mean ± std | worse than random (or diverged) | solved | targets |")
    print("| --- | --- | --- | --- | --- | --- |")
    for task in THESIS_TASKS:
        for method in args.methods:
            runs = shipped_runs(records, method, task)
            if not runs:
                print(f"| {task} | {method} | not run | | | |")
                continue
            print(f"| {task} | {method} | " + " | ".join(verdict(method, task, runs, refs[task])) + " |")
    print()
    print(
        "References on the same episodes: "
        + "; ".join(
            f"{task}: " + ", ".join(f"{name} {score:.3f}" for name, score in scores.items())
            for task, scores in refs.items()
        )
        + "."
    )


if __name__ == "__main__":
    main()
