"""A one-minute look (``make smoke``): reference controllers, then CAI learning two thesis tasks.

Prints the reference controllers' scores on the three tasks, then trains CAI in thesis mode
(online SGD, Gaussian exploration) on ThesisTracking-v0 and on ThesisCartPole-v0, and scores
its greedy policy on the same evaluation episodes, with the shipped thesis-mode settings
(``sb3_contcontrol/hyperparams/thesis/cai.yml``). Takes about a minute on two cores.
"""

import argparse
import time

import numpy as np

from benchmarks.learning import run_one
from benchmarks.scoring import THESIS_TASKS, evaluate, reference_policies, score_unit


def print_reference_scores(n_episodes: int) -> None:
    print(f"Reference controllers, {n_episodes} evaluation episodes each (mean ± std)")
    for env_id in THESIS_TASKS:
        print(f"\n{env_id}: {score_unit(env_id)}")
        for name, policy in reference_policies(env_id).items():
            scores = evaluate(policy, env_id, n_episodes=n_episodes)
            print(f"  {name:<16} {np.mean(scores):9.3f} ± {np.std(scores):.3f}")


def print_cai_learning(steps: int, n_episodes: int) -> None:
    print(f"\nCAI, thesis mode, {steps} steps, seed 0; greedy policy on {n_episodes} evaluation episodes")
    for env_id in ("ThesisTracking-v0", "ThesisCartPole-v0"):
        start = time.perf_counter()
        record = run_one("CAI", env_id, 0, steps, n_episodes)
        curve = ", ".join(f"{score:.2f}" for _, score, *_ in record["curve"])
        print(f"\n{env_id}: {score_unit(env_id)}")
        print(f"  learning curve   {curve}")
        print(f"  final            {record['final_score']:9.3f}  ({time.perf_counter() - start:.0f} s)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=10, help="evaluation episodes per score")
    parser.add_argument("--steps", type=int, default=60_000, help="training steps of each CAI run")
    args = parser.parse_args()
    print_reference_scores(args.episodes)
    print_cai_learning(args.steps, args.episodes)


if __name__ == "__main__":
    main()
