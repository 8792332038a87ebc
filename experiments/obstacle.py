"""Where a policy loses on the obstacle task: behind the wall, or while following.

    python -m experiments.obstacle --methods CAI CAI-var --seeds 0 1 2

Trains each method with its shipped settings (``benchmarks.learning``'s runs, thesis mode for
the thesis's methods, ``--mode replay`` for theirs) and scores the greedy policy on the 10
evaluation episodes, beside greedy pursuit and detour pursuit (which knows the wall). For each
it splits the episodes' steps in two: those on which the wall stands between the agent and the
target (the straight line from one to the other crosses it) and the others, and gives the share
of steps and the mean distance on each, and how many moves the wall cancelled. A policy that
has learned the detour spends few steps behind the wall and is close on them; one that has not
waits under the wall, far from the target, while the target passes over it.

``--trace`` also prints, for each policy, the steps of its first evaluation episode on which the
wall stands between agent and target (every third one): where the agent waits, what it does there,
and whether the wall cancels its moves.

``--teacher P`` is the discovery ablation: during training, in a share P of the episodes (whole
episodes, so that the experience holds whole detours), the action that exploration perturbs is
detour pursuit's instead of the method's own (the update rules are untouched, and the score is
the method's own greedy policy, taught or not). A method
that learns the detour once its experience holds detours, but not from its own exploration, is
limited by discovery, not by what its networks can represent.

``--sigma-shape`` asks whether the shape of σ's decay matters: the run's σ starts where the entry's
``lin_<σ0>`` starts and follows ``power:K`` (σ0 p^K, p the remaining share of the run: K = 1 is the
file's linear decay), ``fraction:F`` (linear, reaching 0 when a share F of the run is done, then 0)
or ``floor:X`` (linear from σ0 to X at the run's end). The update rules are untouched.

``--actor-delay F`` asks whether the actor should wait for the critic: the actor's learning rate β is 0 for
the first share F of the run (the critic learns from the start, and the exploration is around the untrained
actor's output), then the entry's β. It is a hard form of the thesis's delayed actor updates (3.4.2).
"""

import argparse
from collections.abc import Callable, Iterator
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.utils import FloatSchedule, LinearSchedule

from benchmarks.configs import THESIS_METHODS
from benchmarks.learning import add_diagnosis_arguments, build_model
from benchmarks.scoring import greedy_actor
from sb3_contcontrol.envs import DetourPursuitPolicy, GreedyPursuitPolicy
from sb3_contcontrol.envs.reference import crosses

TASK = "ThesisTrackingObstacle-v0"


def episode_steps(policy: Any, seed: int) -> Iterator[dict[str, Any]]:
    """One evaluation episode of the greedy policy, step by step; each step as it is after the move: the
    greedy action, the agent's and the target's positions, the distance, whether the wall cancelled the
    move and whether it stands between agent and target."""
    env = gym.make(TASK)
    base = env.unwrapped
    act = greedy_actor(policy)
    observation, _ = env.reset(seed=seed)
    done = False
    while not done:
        action = act(observation)
        observation, reward, terminated, truncated, info = env.step(action)
        yield {
            "action": np.asarray(action, dtype=float),
            "agent": base.agent.copy(),
            "target": base.target.copy(),
            "distance": -float(reward),
            "blocked": bool(info["blocked"]),
            "behind": crosses(base.agent, base.target, base.obstacle),
        }
        done = terminated or truncated
    env.close()


def anatomy(policy: Any, n_episodes: int = 10, seed: int = 10_000) -> dict[str, float]:
    """The greedy policy's score on the evaluation episodes, split by whether the wall is between."""
    steps = [step for episode in range(n_episodes) for step in episode_steps(policy, seed + episode)]
    behind_mask = np.array([step["behind"] for step in steps])
    distance = np.array([step["distance"] for step in steps])
    return {
        "score": -float(distance.mean()),
        "behind_share": float(behind_mask.mean()),
        "behind_distance": float(distance[behind_mask].mean()) if behind_mask.any() else 0.0,
        "open_distance": float(distance[~behind_mask].mean()) if (~behind_mask).any() else 0.0,
        "blocked_per_episode": sum(step["blocked"] for step in steps) / n_episodes,
    }


def behind_the_wall(policy: Any, seed: int = 10_000) -> list[dict[str, Any]]:
    """The steps of one evaluation episode (the first of :func:`anatomy`'s) on which the wall stands
    between agent and target (:func:`episode_steps`' records, each with its index as ``step``)."""
    return [{"step": index, **step} for index, step in enumerate(episode_steps(policy, seed)) if step["behind"]]


def trace_table(name: str, steps: list[dict[str, Any]], every: int = 3) -> str:
    """:func:`behind_the_wall`'s steps as a table, every ``every``-th one."""
    lines = [
        f"{name}: {len(steps)} steps with the wall between, in the first evaluation episode",
        "| step | agent | target | action | distance | move cancelled |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for row in steps[::every]:
        agent, target, action = (", ".join(f"{v:.2f}" for v in row[key]) for key in ("agent", "target", "action"))
        cancelled = "yes" if row["blocked"] else ""
        lines.append(f"| {row['step']} | ({agent}) | ({target}) | ({action}) | {row['distance']:.2f} | {cancelled} |")
    return "\n".join(lines)


def teach(model: Any, share: float, seed: int, steps: int) -> None:
    """Make detour pursuit's action the exploration centre in a share of ``model``'s training episodes
    (of ``steps`` training steps in all, one env)."""
    if share <= 0:
        return
    import torch as th

    env = gym.make(TASK)
    teacher = DetourPursuitPolicy(env)
    episode_steps = env.spec.max_episode_steps  # the tracking tasks end by truncation only
    own = model._exploration_center_action
    taught_episodes = np.random.default_rng(seed).random(steps // episode_steps + 2) < share

    def center(observation: th.Tensor) -> th.Tensor:
        action = own(observation)
        if taught_episodes[model.num_timesteps // episode_steps]:
            taught = teacher.predict(observation.cpu().numpy())[0]
            return th.as_tensor(taught, dtype=action.dtype, device=action.device).reshape(action.shape)
        return action

    model._exploration_center_action = center


SIGMA_SHAPES: dict[str, Callable[[float], bool]] = {  # each shape and the values it takes
    "power": lambda k: k > 0,
    "fraction": lambda f: 0 < f <= 1,
    "floor": lambda x: x >= 0,
}


def sigma_shape(text: str) -> tuple[str, float]:
    """``--sigma-shape``'s ``KIND:VALUE`` (argparse names the option when it is not one)."""
    kind, _, value = text.partition(":")
    try:
        number = float(value)
    except ValueError:
        number = float("nan")
    if kind not in SIGMA_SHAPES or not SIGMA_SHAPES[kind](number):
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a shape: expected power:K (K > 0), fraction:F (F in (0, 1]) or floor:X (X >= 0)"
        )
    return kind, number


def shaped_sigma(kind: str, value: float, initial: float) -> Callable[[float], float]:
    """σ as a function of the remaining progress p (1 at the start, 0 at the end), from ``initial``:
    σ0 p^K, σ0 max(0, 1 - (1 - p) / F), or X + (σ0 - X) p."""
    if kind == "power":
        return lambda progress: initial * progress**value
    if kind == "fraction":
        return lambda progress: initial * max(0.0, 1.0 - (1.0 - progress) / value)
    if kind == "floor":
        return lambda progress: value + (initial - value) * progress
    raise ValueError(f"sigma shape {kind!r} is unknown: expected one of {tuple(SIGMA_SHAPES)}")


def reshape_sigma(model: Any, kind: str, value: float) -> None:
    """Give ``model``'s Gaussian exploration σ the shape ``kind:value``, from the σ0 its ``lin_<σ0>`` starts at."""
    if not isinstance(getattr(model, "exploration_std", None), LinearSchedule):
        raise ValueError(
            f"--sigma-shape needs exploration_std as 'lin_<σ0>' (a linear decay to reshape), "
            f"got {getattr(model, 'exploration_std', None)!r}"
        )
    # σ and its schedule as the model's own setup makes them from a schedule given to the constructor
    model.exploration_std = shaped_sigma(kind, value, model.exploration_std(1.0))
    model.exploration_std_schedule = FloatSchedule(model.exploration_std)


def actor_delay(text: str) -> float:
    """``--actor-delay``'s share of the run, in [0, 1) (argparse names the option when it is not one)."""
    try:
        share = float(text)
    except ValueError:
        share = float("nan")
    if not 0 <= share < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a share of the run: expected a number in [0, 1)")
    return share


def delay_actor(model: Any, share: float) -> None:
    """Hold ``model``'s actor still for the first ``share`` of the run: β is 0 there, the entry's β after."""
    rate = model.actor_lr_schedule

    def delayed(progress: float) -> float:
        return 0.0 if 1.0 - progress < share else rate(progress)

    model.actor_learning_rate = delayed
    model.actor_lr_schedule = FloatSchedule(delayed)


def row(name: str, result: dict[str, float]) -> str:
    return (
        f"| {name} | {result['score']:.3f} | {100 * result['behind_share']:.0f}% | {result['behind_distance']:.2f} "
        f"| {result['open_distance']:.2f} | {result['blocked_per_episode']:.0f} |"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_diagnosis_arguments(parser)
    parser.add_argument("--teacher", type=float, default=0.0, help="share of training episodes detour pursuit leads")
    parser.add_argument("--trace", action="store_true", help="also print each policy's steps behind the wall")
    parser.add_argument(
        "--sigma-shape", type=sigma_shape, help="σ's decay from the entry's lin_<σ0>: power:K, fraction:F or floor:X"
    )
    parser.add_argument(
        "--actor-delay", type=actor_delay, default=0.0, help="share of the run in [0, 1) with the actor's rate at 0"
    )
    args = parser.parse_args()

    import torch as th

    th.set_num_threads(1)
    print(
        "| policy | score (mean reward per step) | steps with the wall between | distance on them "
        "| distance on the others | moves cancelled per episode |"
    )
    print("| --- | --- | --- | --- | --- | --- |")
    env = gym.make(TASK)
    references = {"greedy pursuit": GreedyPursuitPolicy(env), "detour pursuit": DetourPursuitPolicy(env)}
    for name, policy in references.items():
        print(row(name, anatomy(policy)), flush=True)
    traces = [(name, behind_the_wall(policy)) for name, policy in references.items()] if args.trace else []
    for method in args.methods:
        mode = args.mode if method in THESIS_METHODS else "replay"
        for seed in args.seeds:
            model = build_model(method, TASK, seed, dict(args.set), args.mode)
            if args.teacher > 0 and not hasattr(model, "_exploration_center_action"):
                parser.error(f"--teacher: {method} is not one of the thesis's methods")
            teach(model, args.teacher, seed, args.steps)
            if args.sigma_shape:
                try:
                    reshape_sigma(model, *args.sigma_shape)
                except ValueError as error:
                    parser.error(f"{method}: {error}")
            if args.actor_delay > 0:
                if getattr(model, "actor", None) is None or not hasattr(model, "actor_lr_schedule"):
                    parser.error(f"--actor-delay: {method} has no actor of its own with a learning rate")
                delay_actor(model, args.actor_delay)
            model.learn(args.steps)
            taught = f", taught in {100 * args.teacher:.0f}% of the episodes" if args.teacher > 0 else ""
            shaped = f", σ {':'.join(map(str, args.sigma_shape))}" if args.sigma_shape else ""
            delayed = f", actor still for {100 * args.actor_delay:.0f}% of the run" if args.actor_delay > 0 else ""
            name = f"{method} {mode}, seed {seed}{taught}{shaped}{delayed}"
            print(row(name, anatomy(model)), flush=True)
            if args.trace:
                traces.append((name, behind_the_wall(model)))
    for name, steps in traces:
        print(f"\n{trace_table(name, steps)}")


if __name__ == "__main__":
    main()
