"""Is it the method or this package? Online CACLA written again from its two update rules.

    python -m experiments.cacla_reference --seeds 101 102 103 104 105 106 --jobs 2

Thesis-mode CAI stops near -1.1 a step on the obstacle task, short of the issue's -1.0. To tell the
method from the implementation, this script trains a second, independent CAI: one short loop in plain
PyTorch (autograd and ``torch.optim.SGD``), none of the package's code (no SB3 algorithm, no closed-form
gradients, no exploration or schedule helpers; SB3's ``create_mlp`` stacks the layers), with the
hyperparameters of the shipped thesis-mode entry (``--task``'s, read from ``hyperparams/thesis/cai.yml``;
``--set`` overrides them as ``benchmarks.learning``'s does). Each step, with σ_t = σ0 (1 - t / T)
(the file's ``lin_σ0``):

    sample  u = clip(A(s)) + N(0, σ_t²),  executed a = clip(u)
    δ = c r + γ (1 - terminated) V(s') - V(s)          (c: the reward scale; a time-limit end bootstraps)
    critic: SGD on ½ (c r + γ V(s') - V(s))², V(s') held:  θ_V ← θ_V + α δ ∇V(s)
    actor, only if δ > 0 (δ from before the critic's step): SGD on ½ ‖u - A(s)‖²:  θ_A ← θ_A + β (u - A(s)) ∇A(s)

(the actor's target is u with ``improve_toward: sampled``, a with ``executed``). The greedy policy clip(A(s))
is scored as every run is (``benchmarks.scoring``: the 10 evaluation episodes) with the obstacle's
anatomy (``experiments.obstacle``). If these runs score like the package's on the same seeds, the plateau is
the method's at these settings, not a bug of the package's; the two do not draw the same random numbers,
so they agree in distribution over seeds, not seed by seed.

Runs go one JSON line each to ``--out``; a run already there with the same settings is not run again.
"""

import argparse
import json
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.torch_layers import create_mlp
from torch import nn

from benchmarks.learning import append, assignment, entry, load

TASKS = ("ThesisTrackingObstacle-v0", "ThesisTracking-v0")


class ReferenceCACLA:
    """Online CACLA on one environment, written from its rules alone (the module's docstring).

    :param env: a Gymnasium environment with a Box action space in [-1, 1]
    :param gamma: the discount factor γ
    :param critic_lr: α
    :param actor_lr: β
    :param sigma: σ0, the exploration's standard deviation at the start
    :param decay_sigma: σ decays linearly to 0 over ``total_steps`` (else it stays σ0)
    :param reward_scale: c, the factor on every reward the learner sees
    :param actor_hidden: the actor's hidden sizes
    :param critic_hidden: the critic's hidden sizes
    :param activation: the hidden units
    :param improve_toward: ``"sampled"`` (u, before the clip) or ``"executed"`` (a)
    :param seed: seeds the networks' initial weights, the noise and the first reset
    """

    def __init__(
        self,
        env: gym.Env,
        gamma: float,
        critic_lr: float,
        actor_lr: float,
        sigma: float,
        decay_sigma: bool,
        reward_scale: float,
        actor_hidden: list[int],
        critic_hidden: list[int],
        activation: type[nn.Module] = nn.ReLU,
        improve_toward: str = "sampled",
        seed: int = 0,
    ) -> None:
        if improve_toward not in ("sampled", "executed"):
            raise ValueError(f"improve_toward={improve_toward!r} is unknown: expected 'sampled' or 'executed'")
        self.env, self.gamma, self.reward_scale = env, gamma, reward_scale
        self.sigma, self.decay_sigma, self.improve_toward, self.seed = sigma, decay_sigma, improve_toward, seed
        th.manual_seed(seed)
        self.rng = np.random.default_rng(seed)
        n_obs, n_act = env.observation_space.shape[0], env.action_space.shape[0]
        self.actor = nn.Sequential(*create_mlp(n_obs, n_act, actor_hidden, activation))  # linear outputs
        self.critic = nn.Sequential(*create_mlp(n_obs, 1, critic_hidden, activation))
        self.actor_sgd = th.optim.SGD(self.actor.parameters(), lr=actor_lr)
        self.critic_sgd = th.optim.SGD(self.critic.parameters(), lr=critic_lr)

    def greedy_action(self, observation: np.ndarray) -> np.ndarray:
        """clip(A(s)), the action the greedy policy executes."""
        with th.no_grad():
            action = self.actor(th.as_tensor(observation, dtype=th.float32)).numpy()
        return np.clip(action, -1.0, 1.0)

    def update(
        self, obs: np.ndarray, target: np.ndarray, reward: float, next_obs: np.ndarray, terminated: bool
    ) -> float:
        """One transition's two updates; returns δ (the scaled reward's)."""
        s = th.as_tensor(obs, dtype=th.float32)
        with th.no_grad():
            next_value = 0.0 if terminated else float(self.critic(th.as_tensor(next_obs, dtype=th.float32)))
        value = self.critic(s).squeeze()
        td_target = self.reward_scale * reward + self.gamma * next_value
        delta = td_target - float(value.detach())
        self.critic_sgd.zero_grad()
        (0.5 * (td_target - value) ** 2).backward()
        self.critic_sgd.step()
        if delta > 0:
            self.actor_sgd.zero_grad()
            (0.5 * ((th.as_tensor(target, dtype=th.float32) - self.actor(s)) ** 2).sum()).backward()
            self.actor_sgd.step()
        return delta

    def learn(self, total_steps: int) -> "ReferenceCACLA":
        obs, _ = self.env.reset(seed=self.seed)
        for step in range(total_steps):
            sigma = self.sigma * (1.0 - step / total_steps) if self.decay_sigma else self.sigma
            sample = self.greedy_action(obs) + sigma * self.rng.standard_normal(self.env.action_space.shape)
            executed = np.clip(sample, -1.0, 1.0).astype(np.float32)
            next_obs, reward, terminated, truncated, _ = self.env.step(executed)
            self.update(
                obs, sample if self.improve_toward == "sampled" else executed, float(reward), next_obs, terminated
            )
            obs = next_obs
            if terminated or truncated:
                obs, _ = self.env.reset()
        return self


def from_entry(settings: dict[str, Any], env: gym.Env, seed: int) -> ReferenceCACLA:
    """The reference learner with a thesis-mode CAI entry's values; refuses what it does not implement."""
    from sb3_contcontrol.zoo.config import parse_policy_kwargs

    def constant(name: str) -> float:
        value = settings.get(name)
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            raise ValueError(f"{name}={value!r}: the reference takes a constant rate only")
        return float(value)

    sigma_text = settings.get("exploration_std", 0.1)
    decay = isinstance(sigma_text, str) and sigma_text.startswith("lin_")
    sigma = float(sigma_text[4:]) if decay else float(sigma_text)
    unsupported = {
        key: settings[key]
        for key in ("variance", "exploration", "exploration_center", "actor_update_probability", "n_envs")
        if key in settings
    }
    if unsupported or not settings.get("online", False):
        raise ValueError(f"{unsupported or {'online': False}}: the reference is thesis-mode CAI with Gaussian noise")
    kwargs = parse_policy_kwargs(settings.get("policy_kwargs", "dict()"), "cai")
    net_arch = kwargs.get("net_arch", [64])
    actor_hidden, critic_hidden = (
        (net_arch["pi"], net_arch["vf"]) if isinstance(net_arch, dict) else (net_arch, net_arch)
    )
    critic_lr = constant("learning_rate")
    actor_lr = critic_lr if settings.get("actor_learning_rate") is None else constant("actor_learning_rate")
    return ReferenceCACLA(
        env,
        gamma=float(settings.get("gamma", 0.99)),
        critic_lr=critic_lr,
        actor_lr=actor_lr,
        sigma=sigma,
        decay_sigma=decay,
        reward_scale=float(settings.get("reward_scale", 1.0)),
        actor_hidden=list(actor_hidden),
        critic_hidden=list(critic_hidden),
        activation=kwargs.get("activation_fn", nn.Tanh),
        improve_toward=settings.get("improve_toward", "executed"),
        seed=seed,
    )


def run(task: str, seed: int, steps: int, overrides: dict[str, Any]) -> dict[str, Any]:
    from benchmarks.scoring import evaluate
    from experiments.obstacle import anatomy

    th.set_num_threads(1)
    settings = entry("CAI", task, overrides)
    start = time.perf_counter()
    learner = from_entry(settings, gym.make(task), seed).learn(steps)
    seconds = time.perf_counter() - start
    record = {"task": task, "seed": seed, "steps": steps, "overrides": overrides, "settings": settings}
    record["score"] = float(evaluate(learner, task).mean())
    if task == "ThesisTrackingObstacle-v0":
        record.update(anatomy(learner))
    return {**record, "seconds": seconds}


def key(record: dict[str, Any]) -> tuple:
    return (record["task"], record["seed"], record["steps"], json.dumps(record["settings"], sort_keys=True))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", choices=TASKS, default=TASKS[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[101, 102, 103])
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--set", nargs="*", type=assignment, default=[], help="overrides of the file, key=json")
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--out", type=Path, default=Path("experiments/results/cacla-reference.jsonl"))
    args = parser.parse_args()
    if args.steps <= 0:
        parser.error(f"--steps {args.steps}: expected a number of steps > 0")
    if args.jobs <= 0:
        parser.error(f"--jobs {args.jobs}: expected a number of processes > 0")
    overrides = dict(args.set)
    settings = entry("CAI", args.task, overrides)
    try:  # refuse what the reference does not implement, before any run
        from_entry(settings, gym.make(args.task), 0)
    except ValueError as error:
        parser.error(str(error))
    wanted = {
        seed: key({"task": args.task, "seed": seed, "steps": args.steps, "settings": settings}) for seed in args.seeds
    }
    done = {key(record) for record in load(args.out)}
    todo = [seed for seed in args.seeds if wanted[seed] not in done]
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        runs = [pool.submit(run, args.task, seed, args.steps, overrides) for seed in todo]
        for future in as_completed(runs):
            record = future.result()
            append(args.out, record)
            print(f"{record['task']} reference CACLA seed {record['seed']}: {record['score']:.3f}", flush=True)
    scores = [record["score"] for record in load(args.out) if key(record) in set(wanted.values())]
    print(f"{args.task}: mean {np.mean(scores):.3f} ± {np.std(scores):.3f} over {len(scores)} seeds")


if __name__ == "__main__":
    main()
