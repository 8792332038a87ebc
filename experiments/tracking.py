"""Where a policy loses on the tracking task: catching up, or following once it has.

    python -m experiments.tracking --methods CAI --seeds 0 1 2 --steps 100000

Trains each method with its shipped settings (``benchmarks.learning``'s runs, thesis mode for the
thesis's methods unless ``--mode replay``) and scores the greedy policy on the 10 evaluation
episodes, beside greedy pursuit. Each episode splits at the first step that ends within
``--near`` (0.3) of the target: the steps before it are the catch-up, the rest the following.
The table gives the mean number of catch-up steps, how far the agent moves on each of them (at
most 0.25 per axis: 0.25 along an axis, 0.35 on a diagonal) and the mean distance while
following. Greedy pursuit heads straight for the target's next position with its larger axis at
full speed (0.25 to 0.35 a step, by direction), then stays on the target (its distance while
following is about 0), so a learner's loss against it shows as slower catching up, or as a gap
it keeps.
"""

import argparse
from typing import Any

import gymnasium as gym
import numpy as np

from benchmarks.configs import THESIS_METHODS
from benchmarks.learning import add_diagnosis_arguments, build_model
from benchmarks.scoring import greedy_actor
from sb3_contcontrol.envs import GreedyPursuitPolicy

TASK = "ThesisTracking-v0"


def following(policy: Any, near: float = 0.3, n_episodes: int = 10, seed: int = 10_000) -> dict[str, float]:
    """The greedy policy's score on the evaluation episodes, its catch-up steps and its distance after them."""
    env = gym.make(TASK)
    base = env.unwrapped
    act = greedy_actor(policy)
    scores, catch_up, gaps, speeds = [], [], [], []
    for episode in range(n_episodes):
        observation, _ = env.reset(seed=seed + episode)
        distances, moves, done = [], [], False
        while not done:
            before = base.agent.copy()
            observation, reward, terminated, truncated, _ = env.step(act(observation))
            distances.append(-float(reward))
            moves.append(float(np.linalg.norm(base.agent - before)))
            done = terminated or truncated
        distance = np.array(distances)
        close = np.flatnonzero(distance < near)
        first = int(close[0]) if close.size else len(distance)
        scores.append(-distance.mean())
        catch_up.append(first)
        speeds += moves[:first]
        if first < len(distance):
            gaps.append(distance[first:].mean())
    env.close()
    return {
        "score": float(np.mean(scores)),
        "catch_up": float(np.mean(catch_up)),
        "speed": float(np.mean(speeds)) if speeds else float("nan"),
        "following": float(np.mean(gaps)) if gaps else float("nan"),
        "caught": len(gaps) / n_episodes,
    }


def row(name: str, result: dict[str, float]) -> str:
    return (
        f"| {name} | {result['score']:.3f} | {result['catch_up']:.1f} | {result['speed']:.3f} "
        f"| {result['following']:.3f} | {100 * result['caught']:.0f}% |"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_diagnosis_arguments(parser)
    parser.add_argument("--near", type=float, default=0.3, help="the distance that ends the catch-up")
    args = parser.parse_args()
    if args.near <= 0:
        parser.error(f"--near must be a positive distance, got {args.near}")

    import torch as th

    th.set_num_threads(1)
    print(
        "| policy | score (mean reward per step) | catch-up steps | distance moved per catch-up step "
        "| distance while following | episodes caught up |"
    )
    print("| --- | --- | --- | --- | --- | --- |")
    print(row("greedy pursuit", following(GreedyPursuitPolicy(gym.make(TASK)), args.near)), flush=True)
    for method in args.methods:
        mode = args.mode if method in THESIS_METHODS else "replay"
        for seed in args.seeds:
            model = build_model(method, TASK, seed, dict(args.set), args.mode)
            model.learn(args.steps)
            print(row(f"{method} {mode}, seed {seed}, {args.steps:,} steps", following(model, args.near)), flush=True)


if __name__ == "__main__":
    main()
