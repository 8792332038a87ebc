"""Can the actor's network hold a good tracking policy? An imitation ablation.

    python -m experiments.distill --tasks ThesisTracking-v0 ThesisTrackingObstacle-v0 --seeds 0 1 2

CAI misses its tracking targets (docs/cai.md). Its actor is a small network, so one reading is
that the network cannot represent a better policy, whatever the learning rule. This script
tests that reading apart from reinforcement learning: it builds the method's actor exactly as
the shipped file does (``--method``, CAI by default: the same layers, activations and
initialisation for the seed) and trains it by supervised regression to a reference controller
that knows the task, greedy pursuit on tracking and detour pursuit on the obstacle task. The
states come from DAgger (Ross, Gordon and Bagnell 2011): the first round's episodes are the
reference's own, each later round's are driven by the network as it is, and every visited state
is labelled with the reference's action and kept. ``--rounds`` x ``--episodes`` episodes of
300 steps (by default 10 x 33, about the 100,000 steps CAI trains for); training episodes start
from seeds 20,000 and up, so they never repeat the evaluation episodes (10,000-10,009).

The network is then scored greedily on the evaluation episodes, as every learned policy is
(``experiments.tracking.following`` and ``experiments.obstacle.anatomy`` give the split of the
score). If the imitated network comes close to its teacher, the network can hold the policy and
what CAI lacks is in how it learns; if not, the network is a limit by itself.

The ``imitation`` library has DAgger too, but it pins Stable-Baselines3 2.2 and Gymnasium 0.29,
which this project is past; the loop here is the algorithm's few lines.
"""

import argparse
import json
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from benchmarks.configs import THESIS_METHODS
from benchmarks.learning import append, assignment, build_model, load
from experiments.obstacle import anatomy
from experiments.tracking import following
from sb3_contcontrol.envs import DetourPursuitPolicy, GreedyPursuitPolicy

TASKS = ("ThesisTracking-v0", "ThesisTrackingObstacle-v0")
TRAINING_SEED = 20_000


def reference(env_id: str, env: gym.Env) -> Any:
    """The teacher on ``env_id``: greedy pursuit on open tracking, detour pursuit with the wall."""
    return DetourPursuitPolicy(env) if env_id == "ThesisTrackingObstacle-v0" else GreedyPursuitPolicy(env)


def rollout(env: gym.Env, act: Any, seed: int) -> np.ndarray:
    """The observations of one episode driven by ``act``."""
    observation, _ = env.reset(seed=seed)
    seen, done = [], False
    while not done:
        seen.append(observation)
        observation, _, terminated, truncated, _ = env.step(act(observation))
        done = terminated or truncated
    return np.array(seen, dtype=np.float32)


def fit(actor: Any, observations: np.ndarray, targets: np.ndarray, epochs: int, batch_size: int, seed: int) -> float:
    """Regress ``actor`` on the labelled states (Adam, mean squared error); returns the last epoch's loss."""
    import torch as th

    optimizer = th.optim.Adam(actor.parameters(), lr=1e-3)
    x, y = th.as_tensor(observations), th.as_tensor(targets)
    generator = th.Generator().manual_seed(seed)
    loss_sum = 0.0
    for _ in range(epochs):
        order = th.randperm(len(x), generator=generator)
        loss_sum = 0.0
        for start in range(0, len(x), batch_size):
            batch = order[start : start + batch_size]
            loss = ((actor(x[batch]) - y[batch]) ** 2).mean()
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
            loss_sum += loss.item() * len(batch)
    return loss_sum / len(x)


def distill(
    method: str, env_id: str, seed: int, rounds: int, episodes: int, epochs: int, overrides: dict | None = None
) -> dict[str, Any]:
    """DAgger into ``method``'s actor on ``env_id`` (built from its thesis-mode file with ``overrides``,
    e.g. another ``policy_kwargs``); the record of the run with its evaluation."""
    import torch as th

    th.manual_seed(seed)
    model = build_model(method, env_id, seed, overrides)
    actor = model.policy.actor
    env = gym.make(env_id)
    teacher = reference(env_id, env)
    observations, losses = [], []

    def teacher_action(seen: np.ndarray) -> np.ndarray:
        return teacher.predict(seen)[0]

    for round_index in range(rounds):
        act = teacher_action if round_index == 0 else model.greedy_action
        for episode in range(episodes):
            observations.append(rollout(env, act, TRAINING_SEED + round_index * episodes + episode))
        states = np.concatenate(observations)
        labels = teacher.predict(states)[0]
        actor.set_training_mode(True)
        losses.append(fit(actor, states, labels, epochs, batch_size=256, seed=seed + round_index))
        actor.set_training_mode(False)
    env.close()
    split = anatomy(model) if env_id == "ThesisTrackingObstacle-v0" else following(model)
    return {
        "method": method,
        "task": env_id,
        "seed": seed,
        "rounds": rounds,
        "episodes": episodes,
        "epochs": epochs,
        "overrides": overrides or {},
        "states": int(len(states)),
        "losses": losses,
        "net_arch": getattr(actor, "net_arch", None),
        "activation_fn": getattr(getattr(actor, "activation_fn", None), "__name__", None),
        **split,
    }


def _positive(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive whole number, got {value}")
    return value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--method", default="CAI", choices=list(THESIS_METHODS), help="whose actor network")
    parser.add_argument("--tasks", nargs="+", default=list(TASKS), choices=TASKS)
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2], help="the network's seeds")
    parser.add_argument("--rounds", type=_positive, default=10, help="DAgger rounds (the first the teacher's)")
    parser.add_argument("--episodes", type=_positive, default=33, help="training episodes per round")
    parser.add_argument("--epochs", type=_positive, default=20, help="passes over the states after each round")
    parser.add_argument(
        "--set", nargs="*", default=[], type=assignment, help="overrides of the file's values as key=json"
    )
    parser.add_argument("--out", type=Path, default=Path("experiments/results/distill.jsonl"))
    args = parser.parse_args()

    import torch as th

    th.set_num_threads(1)
    overrides = dict(args.set)

    def key(r: dict) -> tuple:
        settings = json.dumps(r.get("overrides", {}), sort_keys=True)
        return r["method"], r["task"], r["seed"], r["rounds"], r["episodes"], r["epochs"], settings

    done = {key(r) for r in load(args.out)}
    for env_id in args.tasks:
        for seed in args.seeds:
            planned = {"method": args.method, "task": env_id, "seed": seed, "rounds": args.rounds,
                       "episodes": args.episodes, "epochs": args.epochs, "overrides": overrides}  # fmt: skip
            if key(planned) in done:
                continue
            record = distill(args.method, env_id, seed, args.rounds, args.episodes, args.epochs, overrides)
            append(args.out, record)
            print(json.dumps({k: v for k, v in record.items() if k != "losses"}), flush=True)
    print("| task | network | epochs | seed | states | score | last loss |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for r in load(args.out):
        if r["method"] == args.method and r["task"] in args.tasks:
            net = f"{r['net_arch']} {r['activation_fn']}"
            print(
                f"| {r['task']} | {net} | {r['epochs']} | {r['seed']} | {r['states']} | {r['score']:.3f} "
                f"| {r['losses'][-1]:.4f} |"
            )


if __name__ == "__main__":
    main()
