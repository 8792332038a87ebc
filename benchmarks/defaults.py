"""What a new user gets: ``X("MlpPolicy", "ThesisCartPole-v0").learn()``, every default, for each class.

    python -m benchmarks.defaults --seeds 5 --jobs 2

No hyperparameter file, no preset: the constructor's defaults (replay mode), the default
budget of ``learn()`` (100,000 steps) and the task's default (failure) reward. Each run's greedy
policy is scored on the 10 evaluation episodes of ``benchmarks.scoring`` (balanced steps); the
runs go to ``--out`` one JSON line each (with the commit they ran at) and a finished run is
not run again: after changing a default, give a new ``--out``.
"""

import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

from benchmarks.learning import append, load

CLASSES = ("WireFitting", "ADHDP", "InterpolatingActors", "CAI")
TASK = "ThesisCartPole-v0"
RESULTS = Path(__file__).parent / "results"


def commit() -> str:
    import subprocess

    result = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=RESULTS)
    return result.stdout.strip() or "unknown"


def run(name: str, seed: int) -> dict:
    import torch as th

    import sb3_contcontrol
    from benchmarks.scoring import evaluate

    th.set_num_threads(1)
    start = time.perf_counter()
    model = getattr(sb3_contcontrol, name)("MlpPolicy", TASK, seed=seed)
    model.learn()
    scores = evaluate(model, TASK, n_episodes=10)
    return {
        "class": name,
        "task": TASK,
        "seed": seed,
        "steps": model.num_timesteps,
        "commit": commit(),
        "final_scores": scores.tolist(),
        "final_score": float(scores.mean()),
        "seconds": time.perf_counter() - start,
    }


def table(records: list[dict]) -> str:
    lines = ["| class | seeds | median | mean ± std | per seed |", "| --- | --- | --- | --- | --- |"]
    for name in CLASSES:
        runs = sorted((r for r in records if r["class"] == name), key=lambda r: r["seed"])
        if runs:
            scores = np.array([r["final_score"] for r in runs])
            per_seed = ", ".join(f"{s:.0f}" for s in scores)
            lines.append(
                f"| {name} | {len(runs)} | {np.median(scores):.0f} | {scores.mean():.0f} ± {scores.std():.0f} "
                f"| {per_seed} |"
            )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--classes", nargs="+", default=list(CLASSES), choices=CLASSES)
    parser.add_argument("--seeds", type=int, default=5, help="seeds 0 .. N-1")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--out", type=Path, default=RESULTS / "defaults-cartpole.jsonl")
    args = parser.parse_args()

    done = {(r["class"], r["seed"]) for r in load(args.out)}
    todo = [(name, seed) for name in args.classes for seed in range(args.seeds) if (name, seed) not in done]
    print(f"{len(todo)} runs to do", flush=True)
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for future in as_completed([pool.submit(run, name, seed) for name, seed in todo]):
            record = future.result()
            append(args.out, record)
            print(f"{record['class']} seed {record['seed']}: {record['final_score']:.0f}, {record['seconds']:.0f} s")
    print(table(load(args.out)))


if __name__ == "__main__":
    main()
