"""The main job (``make demo``): the reference controllers' scores on the three thesis tasks."""

import argparse

import numpy as np

from benchmarks.scoring import THESIS_TASKS, evaluate, reference_policies, score_unit


def print_reference_scores(n_episodes: int) -> None:
    print(f"Reference controllers, {n_episodes} evaluation episodes each (mean ± std)")
    for env_id in THESIS_TASKS:
        print(f"\n{env_id}: {score_unit(env_id)}")
        for name, policy in reference_policies(env_id).items():
            scores = evaluate(policy, env_id, n_episodes=n_episodes)
            print(f"  {name:<16} {np.mean(scores):9.3f} ± {np.std(scores):.3f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--episodes", type=int, default=10, help="evaluation episodes per controller")
    args = parser.parse_args()
    print_reference_scores(args.episodes)


if __name__ == "__main__":
    main()
