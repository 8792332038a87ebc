"""What would the standard continuous-control tasks cost (issue 46's item 4)? The training CPU-seconds per step
of each method on each task, and the core-hours of the plan they imply (experiments/standard-tasks.md).

    python -m experiments.standard_cost --steps 1000 --out experiments/results/standard-cost.json
    python -m experiments.standard_cost --table experiments/results/standard-cost.json

Each (task, method) is built and trained for ``--steps`` steps past a short warm-up of random actions, one
torch thread, and the training CPU-seconds of the timed steps divided by their number are its cost a step
(every step past ``learning_starts`` makes one update with the batch size of its entry). Evaluation is the
greedy policy's steps, timed on the same model. TD3, SAC and TQC run rl-zoo3's published entry for the task
(its ``default`` where it has none: the MuJoCo v5 tasks); the thesis's methods run their class's preset of
each mode with the package's default networks, since no entry exists for these tasks yet.

The plan the table prices: TD3, SAC and TQC on 10 evaluation seeds; the seven variants in one mode each, each
with an 8-trial study (the equal-budget protocol's) and 10 evaluation seeds; every run the task's budget,
rl-zoo3's TD3 ``n_timesteps`` (capped by ``--cap``), evaluated 10 times on 20 episodes and at the end on 100.
A number measured beside other work is high by the share of the CPU the other work took from caches and
memory; the file records the speed probe (``benchmarks.scoring.speed_probe``) before and after.
"""

import argparse
import json
import time
from datetime import date
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.atomic import write_json
from benchmarks.configs import STANDARD_TASKS as TASKS
from benchmarks.scoring import speed_probe

BASELINES = ("td3", "sac", "tqc")
THESIS = {"CAI thesis": ("CAI", True), "CAI replay": ("CAI", False), "ADHDP replay": ("ADHDP", False)}
VARIANTS, TRIALS, SEEDS = 7, 8, 10
EVALUATIONS, CURVE_EPISODES, FINAL_EPISODES = 10, 20, 100
WARM_UP = 200


def zoo_entry(algo: str, task: str) -> dict[str, Any]:
    """rl-zoo3's published entry for ``task`` (its ``default`` when it has none), with ``"source"`` saying which."""
    import yaml
    from rl_zoo3 import __file__ as zoo_init

    entries = yaml.safe_load((Path(zoo_init).parent / "hyperparams" / f"{algo}.yml").read_text())
    if task in entries:
        return {**entries[task], "source": task}
    return {**entries["default"], "source": "default"}


def baseline_model(algo: str, task: str) -> Any:
    """The zoo's model of ``algo`` on ``task`` from its published entry, built by rl-zoo3's own code."""
    from rl_zoo3 import __file__ as zoo_init

    from sb3_contcontrol.zoo import build_model

    config = Path(zoo_init).parent / "hyperparams" / f"{algo}.yml"
    model, _ = build_model(algo, task, config, seed=0, hyperparams={"learning_starts": WARM_UP})
    return model


def thesis_model(name: str, task: str) -> Any:
    import sb3_contcontrol

    method, online = THESIS[name]
    cls = getattr(sb3_contcontrol, method)
    preset = dict(cls.presets["thesis" if online else "replay"])
    preset["learning_starts"] = 0 if online else WARM_UP
    return cls("MlpPolicy", task, seed=0, **preset)


def cost(model: Any, steps: int, episodes_steps: int) -> dict[str, float]:
    """Training CPU-seconds a step over ``steps`` past the warm-up, and the greedy policy's a step."""
    model.learn(WARM_UP + 50)  # the warm-up and the first updates (allocations) are not timed
    start = time.process_time()
    model.learn(steps, reset_num_timesteps=False)
    train = (time.process_time() - start) / steps
    env = model.get_env()
    obs = env.reset()
    start = time.process_time()
    for _ in range(episodes_steps):
        action, _ = model.predict(obs, deterministic=True)
        obs, *_ = env.step(action)
    return {"train": train, "evaluate": (time.process_time() - start) / episodes_steps}


def measure(tasks: tuple[str, ...], steps: int) -> dict[str, Any]:
    import torch as th

    th.set_num_threads(1)
    data: dict[str, Any] = {"date": date.today().isoformat(), "steps": steps, "probe": [speed_probe()], "tasks": {}}
    for task in tasks:
        row: dict[str, Any] = {"budget": int(float(zoo_entry("td3", task)["n_timesteps"])), "methods": {}}
        for algo in BASELINES:
            entry = zoo_entry(algo, task)
            measured = cost(baseline_model(algo, task), steps, 1000)
            starts = int(float(entry.get("learning_starts", 100)))  # SB3's default: 100
            row["methods"][algo.upper()] = {**measured, "entry": entry["source"], "learning_starts": starts}
            print(task, algo, measured, flush=True)
        for name in THESIS:
            measured = cost(thesis_model(name, task), steps, 1000)
            online = THESIS[name][1]
            row["methods"][name] = {**measured, "entry": "preset", "learning_starts": 0 if online else 100}
            print(task, name, measured, flush=True)
        data["tasks"][task] = row
    data["probe"].append(speed_probe())
    return data


def episode_steps(task: str) -> int:
    import gymnasium as gym

    return gym.spec(task).max_episode_steps or 1000


def table(data: dict[str, Any], cap: int) -> list[str]:
    """The cost per step of each method and the plan's core-hours per task (evaluation episodes at their
    longest: every episode its time limit)."""
    lines = [
        f"Measured {data['date']}, {data['steps']} timed training steps a configuration, one torch thread, speed "
        f"probe {np.mean(data['probe']):.3f} s.",
        "",
        "| task | budget (steps) | " + " | ".join(next(iter(data["tasks"].values()))["methods"]) + " | core-hours |",
        "|---|---|" + "---|" * (len(next(iter(data["tasks"].values()))["methods"]) + 1),
    ]
    total = 0.0
    for task, row in data["tasks"].items():
        budget = min(row["budget"], cap)
        evaluation = (EVALUATIONS * CURVE_EPISODES + FINAL_EPISODES) * episode_steps(task)

        def run_seconds(measured: dict[str, Any], budget: int = budget, evaluation: int = evaluation) -> float:
            # Steps before learning_starts act and store, with no update: priced as an evaluation step.
            starts = min(budget, measured["learning_starts"])
            acting = starts + evaluation
            return (budget - starts) * measured["train"] + acting * measured["evaluate"]

        baselines = sum(run_seconds(row["methods"][algo.upper()]) for algo in BASELINES) * SEEDS
        # The seven variants priced at the dearer of the thesis columns measured: an upper bound per mode.
        variant = max(run_seconds(m) for name, m in row["methods"].items() if name in THESIS)
        hours = (baselines + VARIANTS * (TRIALS + SEEDS) * variant) / 3600
        total += hours
        cells = [f"{1000 * m['train']:.2f} ms" for m in row["methods"].values()]
        capped = f"{budget:,}" + (f" (zoo: {row['budget']:,})" if budget < row["budget"] else "")
        lines.append(f"| {task} | {capped} | " + " | ".join(cells) + f" | {hours:.0f} |")
    lines += [
        "",
        f"Total: {total:.0f} core-hours, {total / 2:.0f} hours of this machine's two cores. Cells: training "
        "CPU-seconds a step. Core-hours: TD3, SAC and TQC on 10 seeds, and 7 variants × (8 trials + 10 seeds) "
        "priced at the dearest thesis-method column, each run its budget (the steps before the entry's "
        f"learning_starts priced as acting steps) plus {EVALUATIONS} × {CURVE_EPISODES} + "
        f"{FINAL_EPISODES} evaluation episodes at their time limit.",
    ]
    return lines


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tasks", nargs="+", default=list(TASKS))
    parser.add_argument("--steps", type=int, default=1000, help="timed training steps a configuration")
    parser.add_argument("--cap", type=int, default=1_000_000, help="the largest budget a task gets")
    parser.add_argument("--out", type=Path)
    parser.add_argument("--table", type=Path, help="print the table of a saved measurement")
    args = parser.parse_args(argv)
    if args.table:
        print("\n".join(table(json.loads(args.table.read_text()), args.cap)))
        return
    if args.steps < 1:
        parser.error(f"--steps must be >= 1, got {args.steps}")
    data = measure(tuple(args.tasks), args.steps)
    if args.out:
        write_json(args.out, data)
    print("\n".join(table(data, args.cap)))


if __name__ == "__main__":
    main()
