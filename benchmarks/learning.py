"""How well the methods learn: final greedy scores over seeds, from the shipped hyperparameter files.

    python -m benchmarks.learning --methods CAI ADHDP ADHDP-delayed TD3 --tasks ThesisCartPole-v0 \
        --seeds 10 --steps 100000 --jobs 2 --out results/learning.jsonl

Each run trains one method on one task with one seed and scores the greedy policy with the
spec's protocol (see ``benchmarks.scoring``). The model is built from the method's shipped file
(``--mode thesis`` by default, or ``replay``; the baselines from ``baselines/``) by rl-zoo3's
own code, exactly as ``python -m sb3_contcontrol.zoo train`` builds it, with ``--set key=json``
overrides (the zoo's ``-params``). Runs go to ``--out`` one JSON line each, written when the run
finishes; a run already in the file is not run again, so an interrupted command picks up where
it stopped. The summary table is printed at the end (and by ``--summary``).
"""

import argparse
import json
import os
import time
from collections import defaultdict
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.configs import BASELINES, THESIS_METHODS, THESIS_TASKS, config_path, zoo_algo
from benchmarks.scoring import CART_POLE_TASKS, PeriodicEvaluation, score_unit

METHODS = (*THESIS_METHODS, *BASELINES)
TASKS = (*THESIS_TASKS, "Pendulum-v1", "MountainCarContinuous-v0")


def entry(method: str, env_id: str, overrides: dict | None = None, mode: str = "thesis") -> dict[str, Any]:
    """What a run uses: the method's shipped entry for the task with the overrides."""
    from sb3_contcontrol.zoo.config import load_entry

    return {**load_entry(config_path(method, mode), env_id), **(overrides or {})}


def recorded_entry(method: str, env_id: str, overrides: dict | None = None, mode: str = "thesis") -> dict[str, Any]:
    """:func:`entry` as a record holds it (JSON: anything else as its string), the ``settings`` of a run."""
    return json.loads(json.dumps(entry(method, env_id, overrides, mode), default=str))


def build_model(
    method: str, env_id: str, seed: int, overrides: dict[str, Any] | None = None, mode: str = "thesis"
) -> Any:
    """The model of ``method`` for ``env_id`` from its shipped file (``mode`` for the thesis's methods)."""
    from sb3_contcontrol.zoo import build_model as zoo_build_model

    model, _ = zoo_build_model(zoo_algo(method), env_id, config_path(method, mode), seed=seed, hyperparams=overrides)
    return model


def add_diagnosis_arguments(parser: argparse.ArgumentParser) -> None:
    """The options the diagnosis scripts (``experiments.obstacle``, ``experiments.tracking``) share: which
    methods to train with their shipped settings (or those with ``--set``'s overrides), on which seeds, in
    which mode, for how many steps."""
    parser.add_argument("--methods", nargs="+", default=["CAI"], choices=[*THESIS_METHODS, *BASELINES])
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    parser.add_argument("--mode", default="thesis", choices=["thesis", "replay"], help="the thesis methods' files")
    parser.add_argument("--steps", type=_training_steps, default=100_000, help="training steps per run (> 0)")
    parser.add_argument("--set", nargs="*", default=[], type=assignment, help="overrides of the files, key=json")


def assignment(text: str) -> tuple[str, Any]:
    """An option's ``NAME=JSON`` (``--set``, ``--env-kwargs``, ``--enqueue``) as (name, value); argparse names
    the option when it is not one (a string value is quoted for JSON: ``improve_toward='"sampled"'``)."""
    name, sep, value = text.partition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"{text!r} is not NAME=JSON, e.g. exploration_std=0.2")
    try:
        return name, json.loads(value)
    except json.JSONDecodeError as error:
        raise argparse.ArgumentTypeError(
            f"{text!r}: {value!r} is not JSON ({error}); a string is quoted twice, e.g. {name}='\"{value}\"'"
        ) from error


def _training_steps(text: str) -> int:
    """``--steps``: a positive whole number of training steps (argparse names the option on error)."""
    steps = int(text)
    if steps < 1:
        raise argparse.ArgumentTypeError(f"must be a positive number of training steps, got {steps}")
    return steps


def run_one(
    method: str,
    env_id: str,
    seed: int,
    steps: int,
    eval_episodes: int,
    overrides: dict | None = None,
    mode: str = "thesis",
    threads: int = 1,
) -> dict:
    """Train and score one run; returns its record (final score, learning curve, wall time).

    ``overrides`` change the file's values (``env_kwargs`` the training env only: evaluation
    always scores the default task). ``threads``: torch's thread count (0: torch's default, one a core).
    """
    import torch as th

    if threads > 0:
        th.set_num_threads(threads)
    model = build_model(method, env_id, seed, overrides, mode)
    evaluation = PeriodicEvaluation(env_id, eval_every=max(steps // 10, 1), n_episodes=eval_episodes)
    start = time.perf_counter()
    failure = None
    try:
        model.learn(steps, callback=evaluation)
    except (ValueError, FloatingPointError) as error:  # a diverged run (DivergenceError, or a NaN SB3 refuses)
        failure = f"diverged at step {model.num_timesteps}: {error}"
    final_scores = evaluation.history[-1][2] if evaluation.history and failure is None else []
    return {
        "method": method,
        "task": env_id,
        "seed": seed,
        "steps": steps,
        "mode": mode if method in THESIS_METHODS else None,
        "overrides": overrides or {},
        "settings": recorded_entry(method, env_id, overrides, mode),
        **({"threads": threads} if threads != 1 else {}),
        "failed": failure,
        "final_score": float(np.mean(final_scores)) if final_scores else float("nan"),
        "final_scores": final_scores,
        "solved": bool(env_id in CART_POLE_TASKS and final_scores and min(final_scores) >= 1000),
        "curve": evaluation.curve(),
        "seconds": time.perf_counter() - start,
    }


def key(record: dict) -> tuple:
    """A run's identity: a run is redone when any of these differ (older records lack ``settings``)."""
    return (
        record["method"],
        record["task"],
        record["seed"],
        record["steps"],
        record.get("mode"),
        json.dumps(record["overrides"], sort_keys=True),
        json.dumps(record.get("settings"), sort_keys=True),
        record.get("threads", 1),
    )


def planned_key(
    method: str, task: str, seed: int, steps: int, mode: str, overrides: dict | None, threads: int = 1
) -> tuple:
    """The :func:`key` that the record of this run will have."""
    settings = recorded_entry(method, task, overrides, mode)
    mode_recorded = mode if method in THESIS_METHODS else None
    return key(
        {"method": method, "task": task, "seed": seed, "steps": steps, "mode": mode_recorded,
         "overrides": overrides or {}, "settings": settings, "threads": threads}
    )  # fmt: skip


def load(path: Path) -> list[dict]:
    """The records of a runs file, one JSON line each. A last line cut short (a write the machine stopped
    in) is left out with a warning, so that the command started again runs that run again; a damaged line
    anywhere else raises, naming it."""
    if not path.exists():
        return []
    lines = [(number, line) for number, line in enumerate(path.read_text().splitlines(), 1) if line.strip()]
    records = []
    for index, (number, line) in enumerate(lines):
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError as error:
            if index < len(lines) - 1:
                raise ValueError(f"{path}, line {number}: not a JSON record ({error})") from error
            print(f"warning: {path}, line {number}: an unfinished last record, left out", flush=True)
    return records


def append(path: Path, record: dict) -> None:
    # One short line per write, flushed and synced: a killed run leaves at worst a partial last line,
    # which load leaves out and the next write cuts off first (it holds no finished record). One command
    # writes a file at a time: a second one appending to it at once could find the first one's line
    # half-written and cut it off.
    if path.exists() and path.stat().st_size > 0:
        with path.open("rb") as stream:
            stream.seek(-1, os.SEEK_END)
            broken = stream.read(1) != b"\n"  # only the last byte is read, unless the last line is cut short
        if broken:
            text = path.read_bytes()
            os.truncate(path, text.rfind(b"\n") + 1)
    with path.open("a") as stream:
        stream.write(json.dumps(record) + "\n")
        stream.flush()
        os.fsync(stream.fileno())


def summarize(records: list[dict]) -> str:
    """Markdown table: per task, method, settings and kind of seed (tuning, 100 and up, or evaluation), the seeds,
    the final score and the best evaluation of each run."""
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for record in records:
        threads = record.get("threads", 1)
        label = " ".join(filter(None, (record["method"], record.get("mode"))))
        label += "" if threads == 1 else f" ({threads or 'default'} threads)"
        tuning = record["seed"] >= 100  # tuning seeds (100 and up) and evaluation seeds are never one row
        groups[(record["task"], label, json.dumps(record["overrides"]), record["steps"], tuning)].append(record)
    lines = [
        "| task | method | settings | steps | seeds | final score (mean ± std) | best evaluation (mean) "
        "| solved at the end |",
        "|---" * 8 + "|",
    ]
    for (task, method, overrides, steps, _), runs in sorted(groups.items()):
        finished = [r for r in runs if not r.get("failed")]
        scores = np.array([r["final_score"] for r in finished])
        final = f"{scores.mean():.3f} ± {scores.std():.3f}" if finished else "-"
        curves = [max(point[1] for point in r["curve"]) for r in runs if r["curve"]]
        best = f"{np.mean(curves):.3f}" if curves else "-"
        solved = f"{sum(r['solved'] for r in runs)}/{len(runs)}" if task in CART_POLE_TASKS else ""
        seeds = f"{len(runs)} ({min(r['seed'] for r in runs)}-{max(r['seed'] for r in runs)})"
        seeds += f", {len(runs) - len(finished)} diverged" if len(finished) < len(runs) else ""
        lines.append(
            f"| {task} | {method} | {overrides if overrides != '{}' else ''} | {steps} | {seeds} "
            f"| {final} | {best} | {solved} |"
        )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--methods", nargs="+", default=["CAI", "ADHDP", "ADHDP-delayed", "TD3"], choices=METHODS)
    parser.add_argument("--tasks", nargs="+", default=list(THESIS_TASKS), choices=TASKS)
    parser.add_argument("--mode", default="thesis", choices=["thesis", "replay"], help="the thesis methods' files")
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0 .. N-1")
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--eval-episodes", type=int, default=10)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument(
        "--set",
        nargs="*",
        default=[],
        type=assignment,
        help="overrides of the file's values as key=json, e.g. exploration_std=0.2",
    )
    parser.add_argument(
        "--env-kwargs",
        nargs="*",
        default=[],
        type=assignment,
        help="training env keywords, e.g. reward_mode='\"failure\"'",
    )
    parser.add_argument(
        "--threads", type=int, default=1, help="torch threads per run (default 1, as the harness; 0: torch's own)"
    )
    parser.add_argument("--out", type=Path, default=Path("results/learning.jsonl"))
    parser.add_argument("--summary", action="store_true", help="only print the table of what --out holds")
    args = parser.parse_args()
    if args.threads < 0:
        parser.error(f"--threads: expected 0 (torch's default) or a positive count, got {args.threads}")

    from sb3_contcontrol.zoo.config import ConfigError

    args.out.parent.mkdir(parents=True, exist_ok=True)
    overrides = dict(args.set)
    if args.env_kwargs:
        overrides["env_kwargs"] = dict(args.env_kwargs)
    if not args.summary:
        done = {key(r) for r in load(args.out)}
        try:
            todo = []
            for task in args.tasks:
                for method in args.methods:
                    build_model(method, task, 0, overrides, args.mode).env.close()  # a bad key stops here
                    for seed in range(args.first_seed, args.first_seed + args.seeds):
                        planned = planned_key(method, task, seed, args.steps, args.mode, overrides, args.threads)
                        if planned not in done:
                            todo.append((method, task, seed))
        except ConfigError as error:
            parser.exit(2, f"error: {error}\n")
        print(f"{len(todo)} runs to do ({len(done)} already in {args.out})", flush=True)
        with ProcessPoolExecutor(max_workers=args.jobs) as pool:
            futures = [
                pool.submit(
                    run_one, m, t, s, args.steps, args.eval_episodes, overrides or None, args.mode, args.threads
                )
                for m, t, s in todo
            ]
            for future in as_completed(futures):
                record = future.result()
                append(args.out, record)
                outcome = record["failed"] or f"{record['final_score']:.3f} ({score_unit(record['task'])})"
                print(
                    f"{record['task']} {record['method']} seed {record['seed']}: {outcome}, {record['seconds']:.0f} s",
                    flush=True,
                )
    print(summarize(load(args.out)))


if __name__ == "__main__":
    main()
