"""The evaluation protocol of the spec: each task's score for one greedy evaluation episode.

- Tracking tasks: mean reward per step (0 is perfect; a random policy scores about -5.2).
- Cart pole: steps balanced, of 1000; an episode is solved when it balances all 1000.
"""

import time
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

import sb3_contcontrol  # noqa: F401  (registers the environments)
from sb3_contcontrol.envs import (
    DetourPursuitPolicy,
    GreedyPursuitPolicy,
    LinearCartPolePolicy,
    PlannedPursuitPolicy,
    RandomPolicy,
)

TRACKING_TASKS = ("ThesisTracking-v0", "ThesisTrackingObstacle-v0")
CART_POLE_TASKS = ("ThesisCartPole-v0",)
THESIS_TASKS = TRACKING_TASKS + CART_POLE_TASKS


def episode_score(env_id: str, rewards: list[float], infos: list[dict[str, Any]]) -> float:
    """The task's score of one finished episode."""
    if env_id in CART_POLE_TASKS:
        return float(infos[-1]["balanced_steps"])
    if env_id in TRACKING_TASKS:
        return float(np.mean(rewards))
    return float(np.sum(rewards))


def greedy_actor(policy: Any) -> Any:
    """``policy``'s greedy action as a function of one observation: the thesis's methods' lean
    ``greedy_action`` (``predict``'s numbers without its per-call overhead), else ``predict(...,
    deterministic=True)`` (SB3's models, the reference controllers)."""
    return getattr(policy, "greedy_action", None) or (lambda seen: policy.predict(seen, deterministic=True)[0])


def evaluate(policy: Any, env_id: str, n_episodes: int = 10, seed: int = 10_000) -> np.ndarray:
    """Score ``policy`` (anything with SB3's ``predict``) greedily on ``n_episodes`` seeded episodes.

    Evaluation seeds are ``seed, seed + 1, ...``: separate from the training seeds. A model
    trained behind ``VecNormalize`` sees the observations as its statistics normalise them (frozen);
    the score is always the raw task's.
    """
    normalizer = policy.get_vec_normalize_env() if hasattr(policy, "get_vec_normalize_env") else None
    greedy = greedy_actor(policy)
    env = gym.make(env_id)
    scores = []
    for episode in range(n_episodes):
        observation, _ = env.reset(seed=seed + episode)
        rewards, infos, done = [], [], False
        while not done:
            seen = normalizer.normalize_obs(observation) if normalizer is not None else observation
            action = greedy(seen)
            observation, reward, terminated, truncated, info = env.step(action)
            rewards.append(float(reward))
            infos.append(info)
            done = terminated or truncated
        scores.append(episode_score(env_id, rewards, infos))
    env.close()
    return np.array(scores)


# The controller each task's normalised score puts at 1 in the protocols' reports (0 is the random policy).
UPPER_REFERENCES = {
    "ThesisTracking-v0": "planned pursuit",
    "ThesisTrackingObstacle-v0": "planned pursuit",
    "ThesisCartPole-v0": "linear (LQR)",
}


def reference_policies(env_id: str, bounds: bool = False) -> dict[str, Any]:
    """The reference controllers reported beside learned scores, by name: the spec's (random; greedy pursuit on
    the tracking tasks, the LQR controller on the cart pole) and, with ``bounds``, the best this project has
    written (detour pursuit on the obstacle; planned pursuit on both tracking tasks, ``UPPER_REFERENCES``)."""
    env = gym.make(env_id)
    policies: dict[str, Any] = {"random": RandomPolicy(env.action_space, seed=0)}
    if env_id in TRACKING_TASKS:
        policies["greedy pursuit"] = GreedyPursuitPolicy(env)
        if bounds and env_id == "ThesisTrackingObstacle-v0":
            policies["detour pursuit"] = DetourPursuitPolicy(env)
        if bounds:
            policies["planned pursuit"] = PlannedPursuitPolicy(env)
    elif env_id in CART_POLE_TASKS:
        policies["linear (LQR)"] = LinearCartPolePolicy(env)
    return policies


def score_unit(env_id: str) -> str:
    return "steps balanced (of 1000)" if env_id in CART_POLE_TASKS else "mean reward per step"


def speed_probe(iterations: int = 200, repeats: int = 3) -> float:
    """The machine's speed, as the CPU-seconds one fixed piece of work takes in this process.

    The work is what these runs do most: ``iterations`` updates of a small network on one sample
    (forward, backward, an SGD step), the median of ``repeats`` timings. A run records it before and
    after training (``probe_cpu_seconds``), so CPU-seconds measured on different days can be told
    apart: the same run's training CPU-seconds scale with it when the machine is slower.

    :param iterations: updates per timing
    :param repeats: timings (the median is returned)
    """
    import torch as th

    if iterations < 1 or repeats < 1:
        raise ValueError(f"iterations and repeats must be >= 1, got {iterations} and {repeats}")
    generator = th.Generator().manual_seed(0)
    net = th.nn.Sequential(th.nn.Linear(4, 64), th.nn.Tanh(), th.nn.Linear(64, 1))
    with th.no_grad():
        for parameter in net.parameters():
            parameter.copy_(th.randn(parameter.shape, generator=generator) * 0.1)
    optimizer = th.optim.SGD(net.parameters(), lr=1e-3)
    sample = th.ones(1, 4)
    timings = []
    for _ in range(repeats):
        start = time.process_time()
        for _ in range(iterations):
            loss = net(sample).square().sum()
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
        timings.append(time.process_time() - start)
    return float(np.median(timings))


class PeriodicEvaluation(BaseCallback):
    """Scores the greedy policy every ``eval_every`` steps (and at the end) with :func:`evaluate`.

    The scores land in ``self.history`` as ``(timesteps, mean score, scores)`` and in the logger
    as ``eval/score``; ``self.seconds`` is the time spent evaluating (to leave out of throughput).
    ``self.cpu_seconds`` holds, for each evaluation, the CPU time the process had spent training
    until then (``time.process_time`` since training started, the evaluations' own left out): the
    compute axis of the learning curves, which counts the work done whatever else shares the machine
    (but not how fast the machine's cores run that day: :func:`speed_probe` measures that).

    :param env_id: the task to evaluate on (a fresh env, separate seeds from training)
    :param eval_every: steps between evaluations
    :param n_episodes: evaluation episodes each time
    :param seed: first evaluation seed
    :param final_episodes: evaluation episodes of the last evaluation, at ``total_steps`` (None: ``n_episodes``);
        the first ``n_episodes`` of them are the earlier evaluations' episodes
    :param total_steps: the run's budget, needed with ``final_episodes``
    """

    def __init__(
        self,
        env_id: str,
        eval_every: int,
        n_episodes: int = 10,
        seed: int = 10_000,
        final_episodes: int | None = None,
        total_steps: int | None = None,
    ) -> None:
        super().__init__()
        if final_episodes is not None and (final_episodes < 1 or total_steps is None):
            raise ValueError(f"final_episodes={final_episodes!r}: expected a count >= 1, with total_steps given")
        self.env_id = env_id
        self.eval_every = eval_every
        self.n_episodes = n_episodes
        self.final_episodes = final_episodes
        self.total_steps = total_steps
        self.eval_seed = seed
        self.history: list[tuple[int, float, list[float]]] = []
        self.cpu_seconds: list[float] = []
        self.seconds = 0.0
        self._next = eval_every
        self._cpu_start = time.process_time()
        self._eval_cpu = 0.0

    def _on_training_start(self) -> None:
        self._cpu_start = time.process_time()
        self._eval_cpu = 0.0

    def _evaluate(self) -> None:
        start, cpu_start = time.perf_counter(), time.process_time()
        self.cpu_seconds.append(cpu_start - self._cpu_start - self._eval_cpu)
        final = self.final_episodes is not None and self.num_timesteps >= self.total_steps
        episodes = self.final_episodes if final else self.n_episodes
        scores = evaluate(self.model, self.env_id, episodes, self.eval_seed)
        self.history.append((self.num_timesteps, float(np.mean(scores)), scores.tolist()))
        self.logger.record("eval/score", float(np.mean(scores)))
        self.seconds += time.perf_counter() - start
        self._eval_cpu += time.process_time() - cpu_start

    def curve(self) -> list[list[float]]:
        """The learning curve as the run files keep it: ``[timesteps, mean score, training CPU-seconds]``."""
        return [[t, score, cpu] for (t, score, _), cpu in zip(self.history, self.cpu_seconds, strict=True)]

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next:
            self._next += self.eval_every
            self._evaluate()
        return True

    def _on_training_end(self) -> None:
        if not self.history or self.history[-1][0] != self.num_timesteps:
            self._evaluate()


def references_table(n_episodes: int = 10) -> str:
    """A markdown table of the reference controllers' scores on each thesis task, on the evaluation
    episodes every benchmark scores on (seeds 10,000 and up), with detour pursuit on the obstacle task."""
    lines = ["| task (unit) | controller | score |", "| --- | --- | --- |"]
    for env_id in THESIS_TASKS:
        policies = reference_policies(env_id)
        if env_id == "ThesisTrackingObstacle-v0":
            policies["detour pursuit"] = DetourPursuitPolicy(gym.make(env_id))
        for name, policy in policies.items():
            score = float(np.mean(evaluate(policy, env_id, n_episodes=n_episodes)))
            lines.append(f"| {env_id} ({score_unit(env_id)}) | {name} | {score:.3f} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(references_table(), end="")
