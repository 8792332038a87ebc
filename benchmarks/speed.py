"""Throughput of the thesis's methods against SB3's DDPG (thesis mode) or TD3 (replay mode).

    python -m benchmarks.speed --mode thesis --steps 5000 --rounds 5
    python -m benchmarks.speed --mode replay --steps 3000 --rounds 3
    python -m benchmarks.speed --rss 100000          # peak memory of a 100,000-step run of each
    python -m benchmarks.speed --profile CAI         # where one method's time goes
    python -m benchmarks.speed --evaluation          # the harness's evaluation: greedy_action against predict
    python -m benchmarks.speed --out benchmarks/results/speed.json   # keep the measurement (under its mode)
    python -m benchmarks.speed --table benchmarks/results/speed.json # its tables, as the docs show them

Thesis mode: every method with its thesis-mode preset and one hidden layer of 64 units; DDPG
as close to online learning as SB3's DDPG goes (batch size 1, buffer size 1, learning from the
first step, τ = 1, so its target copies equal the online networks), the same network.
Replay mode: every method with its replay-mode preset against TD3, both with two hidden layers
of 64 and minibatches of 256 (100 random steps first, one gradient step per env step).

Steps per second count collection and update together (``model.learn``), on one core, on
ThesisCartPole-v0 by default. The methods run in turns within each round, so that a slow
moment of this shared machine hits all of them alike; each figure reported is the median over
rounds of a method's steps/s divided by the baseline's in the same round.
"""

import argparse
import cProfile
import json
import pstats
import resource
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch as th
from stable_baselines3 import DDPG, TD3

from benchmarks.atomic import write_json
from benchmarks.compute import commit
from benchmarks.scoring import speed_probe
from sb3_contcontrol import ADHDP, CAI, DelayedActorUpdates, InterpolatingActors, WireFitting

NETS = {"thesis": [64], "replay": [64, 64]}
BATCH = {"thesis": 1, "replay": 256}

VARIANTS: dict[str, tuple[type, dict[str, Any]]] = {
    "CAI": (CAI, {}),
    "CAI+Var": (CAI, {"variance": True}),
    "ADHDP": (ADHDP, {}),
    "ADHDP delayed": (ADHDP, {"actor_update_probability": DelayedActorUpdates()}),
    "Wire Fitting": (WireFitting, {}),
    "Interpolating Actors": (InterpolatingActors, {}),
    "Interpolating Actors delayed": (InterpolatingActors, {"actor_update_probability": DelayedActorUpdates()}),
}


def make_method(name: str, mode: str) -> Callable[[str], Any]:
    """A constructor of one method (or the mode's baseline) on an env id."""
    net = {"net_arch": NETS[mode]}
    if name == "DDPG":
        return lambda env_id: DDPG(
            "MlpPolicy", env_id, buffer_size=1, batch_size=1, learning_starts=0, tau=1.0, policy_kwargs=net, seed=0
        )
    if name == "TD3":
        return lambda env_id: TD3("MlpPolicy", env_id, batch_size=BATCH["replay"], policy_kwargs=net, seed=0)
    algorithm, kwargs = VARIANTS[name]
    settings = {**algorithm.presets[mode], "policy_kwargs": net, **kwargs}
    if mode == "replay":
        settings["batch_size"] = BATCH["replay"]
    return lambda env_id: algorithm("MlpPolicy", env_id, seed=0, **settings)


def baseline(mode: str) -> str:
    return "DDPG" if mode == "thesis" else "TD3"


def steps_per_second(make: Callable[[str], Any], env_id: str, steps: int) -> float:
    model = make(env_id)
    model.learn(300)  # warm up: allocations, first episodes, the replay mode's random steps
    start = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    return steps / (time.perf_counter() - start)


def peak_rss(name: str, mode: str, env_id: str, steps: int) -> float:
    """Peak resident memory (MiB) of a fresh process that builds the method and learns ``steps``."""
    code = (
        "import resource, torch; torch.set_num_threads(1)\n"
        "from benchmarks.speed import make_method\n"
        f"make_method({name!r}, {mode!r})({env_id!r}).learn({steps})\n"
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
    )
    output = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return int(output.split()[-1]) / 1024  # ru_maxrss is in KiB on Linux


def evaluation_speed(names: list[str], env_id: str, rounds: int) -> None:
    """µs per greedy evaluation step (the policy's action plus the env's step), through SB3's
    ``predict`` and through the methods' ``greedy_action``, in turns; the same episodes and scores."""
    import numpy as np

    from benchmarks.scoring import evaluate

    class Predict:  # the model seen through predict() only
        def __init__(self, model: Any) -> None:
            self.predict = model.predict

    print("| method | predict (µs/step) | greedy_action (µs/step) | ratio |\n|---|---|---|---|")
    for name in names:
        model = make_method(name, "thesis")(env_id)
        model.learn(300)
        times: dict[str, list[float]] = {"predict": [], "greedy": []}
        for _ in range(rounds):
            for key, policy in (("predict", Predict(model)), ("greedy", model)):
                start = time.perf_counter()
                scores = evaluate(policy, env_id, n_episodes=3)
                steps = 3 * 1000 if env_id == "ThesisCartPole-v0" else 3 * 300
                times[key].append((time.perf_counter() - start) / max(steps, 1) * 1e6)
                if key == "predict":
                    reference = scores
                else:
                    assert np.array_equal(scores, reference), "greedy_action changed the scores"
        slow, fast = statistics.median(times["predict"]), statistics.median(times["greedy"])
        print(f"| {name} | {slow:.0f} | {fast:.0f} | {slow / fast:.2f} |", flush=True)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="ThesisCartPole-v0")
    parser.add_argument("--mode", default="thesis", choices=sorted(NETS))
    parser.add_argument("--steps", type=int, default=5000, help="timed steps per method and round")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--methods", nargs="+", help="a subset of the thesis's variants (the baseline always runs)")
    parser.add_argument("--rss", type=int, metavar="STEPS", help="instead: peak memory of a run of STEPS steps")
    parser.add_argument("--profile", metavar="METHOD", help="instead: profile one method (or the baseline)")
    parser.add_argument("--evaluation", action="store_true", help="instead: time the evaluation's greedy steps")
    parser.add_argument("--out", type=Path, help="keep the measurement in this JSON file, under its mode")
    parser.add_argument("--table", type=Path, metavar="FILE", help="instead: print the tables of a file --out wrote")
    args = parser.parse_args(argv)
    if args.table is not None:
        records = json.loads(args.table.read_text())
        print("\n".join(table(record) for record in records.values()), end="")
        return
    th.set_num_threads(1)

    unknown = sorted(set(args.methods or ()) - set(VARIANTS))
    if unknown:
        parser.error(f"--methods: unknown {unknown}; expected some of {sorted(VARIANTS)}")
    names = [baseline(args.mode), *(name for name in VARIANTS if name in (args.methods or VARIANTS))]

    if args.profile is not None:
        if args.profile not in names:
            parser.error(f"--profile: unknown {args.profile!r}; expected one of {names}")
        model = make_method(args.profile, args.mode)(args.env)
        model.learn(300)
        profile = cProfile.Profile()
        profile.runcall(model.learn, args.steps, reset_num_timesteps=False)
        pstats.Stats(profile).sort_stats("tottime").print_stats(25)
        return

    if args.evaluation:
        evaluation_speed(names[1:], args.env, args.rounds)
        return

    if args.rss is not None:
        print(f"| method | peak RSS of a {args.rss:,}-step run, {args.mode} mode (MiB) |\n|---|---|")
        for name in names:
            print(f"| {name} | {peak_rss(name, args.mode, args.env, args.rss):.0f} |", flush=True)
        print(f"(this process, imports only: {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB)")
        return

    speeds: dict[str, list[float]] = {name: [] for name in names}
    probe = speed_probe()
    for round_index in range(args.rounds):
        for name in names:
            speeds[name].append(steps_per_second(make_method(name, args.mode), args.env, args.steps))
        line = ", ".join(f"{name} {values[-1]:.0f}" for name, values in speeds.items())
        print(f"round {round_index + 1}: steps/s {line}", flush=True)
    record = {
        "env": args.env,
        "mode": args.mode,
        "net": NETS[args.mode],
        "steps": args.steps,
        "rounds": args.rounds,
        "baseline": baseline(args.mode),
        "date": time.strftime("%Y-%m-%d"),
        "commit": commit(),
        "speed_probe": [probe, speed_probe()],
        "steps_per_second": speeds,
    }
    print()
    print(table(record), end="")
    if args.out is not None:
        records = json.loads(args.out.read_text()) if args.out.exists() else {}
        records[args.mode] = record
        write_json(args.out, records)


def table(record: dict[str, Any]) -> str:
    """The throughput table of one measurement (``--out``'s record): each method's median steps/s and the
    median over rounds of its ratio to the baseline's steps/s in the same round."""
    base = record["steps_per_second"][record["baseline"]]
    lines = [
        f"{record['env']}, {record['mode']} mode, net {record['net']}, {record['steps']} steps x {record['rounds']} "
        f"rounds; measured {record['date']} (commit {record['commit']}, speed_probe "
        f"{min(record['speed_probe']):.3f} s)",
        "",
        f"| method | steps/s (median) | ratio to {record['baseline']} (median of per-round ratios) |",
        "|---|---|---|",
    ]
    for name, values in record["steps_per_second"].items():
        ratios = [value / reference for value, reference in zip(values, base, strict=True)]
        lines.append(f"| {name} | {statistics.median(values):.0f} | {statistics.median(ratios):.2f} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
