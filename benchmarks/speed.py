"""Thesis-mode throughput: steps per second (collection plus update) against SB3's DDPG.

    python -m benchmarks.speed --steps 5000 --rounds 5

Every method runs with the same network size (two hidden layers of 64) on the same task;
DDPG gets batch size 1, buffer size 1, learning from the first step and tau = 1 (its target
copies equal the online networks), i.e. as close to online learning as SB3's DDPG goes. The
methods are timed in turns within each round, so that a slow moment of this shared machine
hits all of them alike; the figure reported is the median over rounds of each method's
steps/s divided by DDPG's in the same round.
"""

import argparse
import statistics
import time
from collections.abc import Callable
from typing import Any

import torch as th
from stable_baselines3 import DDPG

from sb3_contcontrol import ADHDP, CAI, DelayedActorUpdates, InterpolatingActors, WireFitting

NET_ARCH = [64, 64]


def thesis_methods() -> dict[str, Callable[[str], Any]]:
    def thesis(algorithm: type, **kwargs: Any) -> Callable[[str], Any]:
        settings = {**algorithm.presets["thesis"], "policy_kwargs": {"net_arch": NET_ARCH}, **kwargs}
        return lambda env_id: algorithm("MlpPolicy", env_id, seed=0, **settings)

    return {
        "CAI": thesis(CAI),
        "CAI+Var": thesis(CAI, variance=True),
        "ADHDP": thesis(ADHDP),
        "ADHDP delayed": thesis(ADHDP, actor_update_probability=DelayedActorUpdates()),
        "Wire Fitting": thesis(WireFitting),
        "Interpolating Actors": thesis(InterpolatingActors),
        "Interpolating Actors delayed": thesis(InterpolatingActors, actor_update_probability=DelayedActorUpdates()),
    }


def ddpg(env_id: str) -> DDPG:
    return DDPG(
        "MlpPolicy",
        env_id,
        buffer_size=1,
        batch_size=1,
        learning_starts=0,
        tau=1.0,
        policy_kwargs={"net_arch": NET_ARCH},
        seed=0,
    )


def steps_per_second(make: Callable[[str], Any], env_id: str, steps: int) -> float:
    model = make(env_id)
    model.learn(200)  # warm up: allocations, first episodes
    start = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    return steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="ThesisCartPole-v0")
    parser.add_argument("--steps", type=int, default=5000, help="timed steps per method and round")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--methods", nargs="+", help="a subset of the thesis methods (DDPG always runs)")
    args = parser.parse_args()
    th.set_num_threads(1)

    available = thesis_methods()
    unknown = sorted(set(args.methods or ()) - set(available))
    if unknown:
        parser.error(f"--methods: unknown {unknown}; expected some of {sorted(available)}")
    methods = {"DDPG": ddpg, **{name: make for name, make in available.items() if name in (args.methods or available)}}
    speeds: dict[str, list[float]] = {name: [] for name in methods}
    for round_index in range(args.rounds):
        for name, make in methods.items():
            speeds[name].append(steps_per_second(make, args.env, args.steps))
        line = ", ".join(f"{name} {values[-1]:.0f}" for name, values in speeds.items())
        print(f"round {round_index + 1}: steps/s {line}", flush=True)

    print(f"\n{args.env}, thesis mode, net {NET_ARCH}, {args.steps} steps x {args.rounds} rounds")
    print("| method | steps/s (median) | ratio to DDPG (median of per-round ratios) |")
    print("|---|---|---|")
    for name, values in speeds.items():
        ratios = [value / base for value, base in zip(values, speeds["DDPG"], strict=True)]
        print(f"| {name} | {statistics.median(values):.0f} | {statistics.median(ratios):.2f} |")


if __name__ == "__main__":
    main()
