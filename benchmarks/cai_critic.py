"""Is it CAI's critic or CAI's rule? An ablation that judges CAI's tried actions with a Q critic.

    python -m benchmarks.cai_critic --critic state action --seeds 101 102 103 --jobs 2

On the obstacle task, replay mode lifts every method whose critic is an action value Q(s, a) to
about -0.8 a step, and does not lift CAI, tuned or not (docs/cai.md). CAI differs from them in
two ways at once: its critic is a state value V(s), and its actor moves toward a tried action
(when that action did better than expected) instead of climbing the critic's action gradient.
This script separates the two. ``--critic state`` is CAI as shipped (replay mode, the file's
obstacle entry); ``--critic action`` keeps everything of it (the exploration, the replay, the
rates, the actor's rule and its target a) but replaces the test: the critic learns Q(s, a) by
one-step TD toward r + γ (1 - done) Q'(s', clip(A(s'))) from a Polyak-averaged copy Q', and
the actor moves toward the stored a when

    Q(s, clip(a)) > Q(s, clip(A(s)))

that is, when the tried action is better than the actor's own under the current Q, where CAI
asks whether r + γ V(s') beat V(s), a test of the behaviour at the time the sample was taken. If
the Q-judged rule reaches the Q methods' scores, CAI's state-value critic is what holds it back
here; if not, the rule of moving toward tried actions is. Not a shipped variant: an ablation.

Runs go one JSON line each to ``--out`` (a run already there is not run again).
"""

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.torch_layers import create_mlp
from stable_baselines3.common.utils import polyak_update, update_learning_rate
from torch import nn
from torch.nn import functional as F

from benchmarks.learning import append, build_model, load
from benchmarks.obstacle import TASK, anatomy
from sb3_contcontrol import CAI


class QJudgedCAI(CAI):
    """CAI (replay mode) whose actor test is Q(s, clip(a)) > Q(s, clip(A(s))), from an action-value
    critic with a Polyak target, in place of δ > 0 from the state value. Build it from a CAI model
    with :meth:`from_cai`, which keeps every setting and network of that model."""

    @classmethod
    def from_cai(cls, model: CAI) -> "QJudgedCAI":
        if model.online:
            raise ValueError("QJudgedCAI: replay mode only (online=False)")
        model.__class__ = cls
        model._setup_action_value_critic()
        return model  # type: ignore[return-value]

    def _setup_action_value_critic(self) -> None:
        """Q(s, a): the V critic's hidden layers and activation, the actions beside the observation."""
        net_arch, activation_fn = self.policy.critic_net_arch, self.policy.activation_fn
        inputs = int(self.observation_space.shape[0] + self.action_space.shape[0])
        self.q_net = nn.Sequential(*create_mlp(inputs, 1, net_arch, activation_fn)).to(self.device)
        self.q_target = nn.Sequential(*create_mlp(inputs, 1, net_arch, activation_fn)).to(self.device)
        self.q_target.load_state_dict(self.q_net.state_dict())
        self.q_optimizer = th.optim.Adam(self.q_net.parameters(), lr=self.lr_schedule(1.0))
        self.tau = self.tau if self.tau is not None else 0.005

    def train(self, gradient_steps: int, batch_size: int = 256) -> None:
        critic_lr, actor_lr = self._current_learning_rates()
        update_learning_rate(self.q_optimizer, critic_lr)
        update_learning_rate(self.actor.optimizer, actor_lr)
        for _ in range(gradient_steps):
            self._n_updates += 1
            data = self._sample_replay(batch_size)
            discounts = data.discounts if data.discounts is not None else self.gamma
            executed = data.actions.clamp(-1.0, 1.0)
            with th.no_grad():
                next_actions = self.actor(data.next_observations).clamp(-1.0, 1.0)
                next_q = self.q_target(th.cat((data.next_observations, next_actions), dim=1))
                target = data.rewards + (1 - data.dones) * discounts * next_q
            q = self.q_net(th.cat((data.observations, executed), dim=1))
            critic_loss = 0.5 * F.mse_loss(q, target)
            self.q_optimizer.zero_grad()
            critic_loss.backward()
            self.q_optimizer.step()
            # The actor's rule as CAI's, ½ mean w |A(s) - a|², with w = [Q(s, clip(a)) > Q(s, clip(A(s)))].
            with th.no_grad():
                own = self.q_net(th.cat((data.observations, self.actor(data.observations).clamp(-1.0, 1.0)), dim=1))
                weights = (self.q_net(th.cat((data.observations, executed), dim=1)) > own).float()
            if bool(weights.any()) and self._draw_actor_update():
                squared_error = (self.actor(data.observations) - data.actions).square().sum(dim=1, keepdim=True)
                actor_loss = 0.5 * (weights * squared_error).mean()
                self.actor.optimizer.zero_grad()
                actor_loss.backward()
                self.actor.optimizer.step()
            polyak_update(self.q_net.parameters(), self.q_target.parameters(), self.tau)
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")


def run(critic: str, seed: int, steps: int, overrides: dict[str, Any]) -> dict[str, Any]:
    """Train CAI (replay mode, the file's obstacle entry) with ``critic`` judging its actions; its record."""
    th.set_num_threads(1)
    model = build_model("CAI", TASK, seed, overrides or None, mode="replay")
    if critic == "action":
        model = QJudgedCAI.from_cai(model)
    start = time.perf_counter()
    model.learn(steps)
    return {
        "critic": critic,
        "task": TASK,
        "seed": seed,
        "steps": steps,
        "overrides": overrides,
        "seconds": time.perf_counter() - start,
        **anatomy(model),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--critic", nargs="+", default=["state", "action"], choices=["state", "action"])
    parser.add_argument("--seeds", nargs="+", type=int, default=[101, 102, 103])
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--set", nargs="*", default=[], help="overrides of the replay file's values as key=json")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/cai-critic-ablation.jsonl"))
    args = parser.parse_args()
    if args.steps < 1:
        parser.error(f"--steps must be a positive number of training steps, got {args.steps}")
    overrides = {item.split("=", 1)[0]: json.loads(item.split("=", 1)[1]) for item in args.set}

    def key(r: dict) -> tuple:
        return r["critic"], r["seed"], r["steps"], json.dumps(r["overrides"], sort_keys=True)

    done = {key(r) for r in load(args.out)}
    todo = [
        (critic, seed)
        for critic in args.critic
        for seed in args.seeds
        if key({"critic": critic, "seed": seed, "steps": args.steps, "overrides": overrides}) not in done
    ]
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run, critic, seed, args.steps, overrides) for critic, seed in todo]
        for future in as_completed(futures):
            record = future.result()
            append(args.out, record)
            print(json.dumps(record), flush=True)
    print("| critic | settings | seed | score | steps with the wall between | distance on them | distance elsewhere |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for r in sorted(load(args.out), key=lambda r: (r["critic"], json.dumps(r["overrides"]), r["seed"])):
        settings = json.dumps(r["overrides"]) if r["overrides"] else ""
        print(
            f"| {r['critic']} | {settings} | {r['seed']} | {r['score']:.3f} | {100 * r['behind_share']:.0f}% "
            f"| {r['behind_distance']:.2f} | {r['open_distance']:.2f} |"
        )
    scores = {}
    for r in load(args.out):
        scores.setdefault((r["critic"], json.dumps(r["overrides"])), []).append(r["score"])
    for (critic, settings), values in sorted(scores.items()):
        print(f"{critic} {settings}: mean {np.mean(values):.3f} over {len(values)} seeds")


if __name__ == "__main__":
    main()
