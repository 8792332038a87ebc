"""Is it CAI's critic or CAI's rule? An ablation that judges CAI's tried actions with a Q critic.

    python -m experiments.cai_critic --critic state action --seeds 101 102 103 --jobs 2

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

``--task ThesisTracking-v0`` runs it on tracking (the record then holds the catch-up measures of
``experiments.tracking``) and ``--mode thesis`` on the thesis-mode file: there Q takes one plain SGD
step a transition, at the V critic's rate, toward r + γ (1 - done) Q(s', clip(A(s'))) (no target
network, as in thesis mode), and the test is taken before that step, as CAI takes δ.

``--trace-lambda`` (thesis mode, ``--critic state``) asks whether CAI's state value only propagates
too slowly: V learns by TD(λ) with eligibility traces (:class:`TracedCAI`), while the actor's test stays
the one-step δ > 0.

Runs go one JSON line each to ``--out``, with the settings they used (the file's entry with the
``--set`` overrides); a run already there with the same settings is not run again, so a changed
hyperparameter file runs again instead of reusing the records of the old one.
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

from benchmarks.learning import append, assignment, build_model, load, recorded_entry
from experiments.obstacle import TASK as OBSTACLE
from experiments.obstacle import anatomy
from experiments.tracking import TASK as TRACKING
from experiments.tracking import following
from sb3_contcontrol import CAI


class QJudgedCAI(CAI):
    """CAI whose actor test is Q(s, clip(a)) > Q(s, clip(A(s))), from an action-value critic, in
    place of δ > 0 from the state value. Replay mode: Q learns from minibatches with Adam and a
    Polyak target; thesis mode: one plain SGD step a transition at the V critic's rate, bootstrapping
    from Q itself, the test taken before the step as CAI takes δ. Build it from a CAI model with
    :meth:`from_cai`, which keeps every setting and network of that model."""

    @classmethod
    def from_cai(cls, model: CAI) -> "QJudgedCAI":
        model.__class__ = cls
        model._setup_action_value_critic()
        return model  # type: ignore[return-value]

    def _setup_action_value_critic(self) -> None:
        """Q(s, a): the V critic's hidden layers and activation, the actions beside the observation; in
        replay mode also its Polyak target and Adam optimiser."""
        net_arch, activation_fn = self.policy.critic_net_arch, self.policy.activation_fn
        inputs = int(self.observation_space.shape[0] + self.action_space.shape[0])
        self.q_net = nn.Sequential(*create_mlp(inputs, 1, net_arch, activation_fn)).to(self.device)
        if self.online:  # thesis mode: plain SGD on q_net itself, no target and no optimiser
            return
        self.q_target = nn.Sequential(*create_mlp(inputs, 1, net_arch, activation_fn)).to(self.device)
        self.q_target.load_state_dict(self.q_net.state_dict())
        self.q_optimizer = th.optim.Adam(self.q_net.parameters(), lr=self.lr_schedule(1.0))
        self.tau = self.tau if self.tau is not None else 0.005

    def _train_online(self) -> None:
        """Thesis mode: θ_Q ← θ_Q + α δ_Q ∂Q(s, a)/∂θ_Q with δ_Q = r + γ (1 - done) Q(s', clip(A(s'))) - Q(s, a),
        and, where Q(s, clip(a)) > Q(s, clip(A(s))) before that step, θ_A ← θ_A + β (a - A(s)) ∂A(s)/∂θ_A."""
        self._n_updates += 1
        obs_and_next, actions, rewards, bootstrap = self._take_online_transition()
        critic_lr, actor_lr = self._current_learning_rates()
        n = actions.shape[0]
        obs, next_obs = obs_and_next[:n], obs_and_next[n:]
        executed = actions.clamp(-1.0, 1.0)
        with th.no_grad():
            next_q = self.q_net(th.cat((next_obs, self._actor_action(next_obs).clamp(-1.0, 1.0)), dim=1))
            own = self.q_net(th.cat((obs, self._actor_action(obs).clamp(-1.0, 1.0)), dim=1))
        q = self.q_net(th.cat((obs, executed), dim=1))
        better = (q.detach() > own).float()
        td_error = (rewards + bootstrap * next_q - q).detach()
        self.q_net.zero_grad()
        q.backward(td_error)  # each parameter's .grad is δ_Q ∂Q(s, a)/∂θ
        q_params = list(self.q_net.parameters())
        self._sgd_step(q_params, tuple(parameter.grad for parameter in q_params), critic_lr)
        with th.no_grad():
            if bool(better.any()) and self._draw_actor_update():
                policy_actions, actor_cache = self._actor_form.forward(obs)
                direction = (actions - policy_actions) * better
                self._sgd_step(self._actor_params, self._actor_form.backward(actor_cache, direction)[0], actor_lr)

    def train(self, gradient_steps: int, batch_size: int = 256) -> None:
        if self.online:
            self._train_online()
            return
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


class TracedCAI(CAI):
    """CAI whose thesis-mode critic learns by TD(λ) with accumulating eligibility traces, the actor's test
    (the one-step δ > 0) and rule unchanged:

        e ← γ λ e + ∂V(s)/∂θ_V,   θ_V ← θ_V + α δ e,   e ← 0 when an episode ends (terminated or truncated)

    With λ = 0 it is CAI's TD(0) critic (eq. 3.4). One env, thesis mode. Build it from a CAI model with
    :meth:`from_cai`, which keeps every setting and network of that model."""

    trace_lambda: float = 0.0

    @classmethod
    def from_cai(cls, model: CAI, trace_lambda: float) -> "TracedCAI":
        if not 0.0 <= trace_lambda < 1.0:
            raise ValueError(f"trace_lambda={trace_lambda!r} is out of range: expected a number in [0, 1)")
        if not model.online or model.n_envs != 1:
            raise ValueError("TracedCAI needs thesis mode (online=True) and one env")
        model.__class__ = cls
        model.trace_lambda = float(trace_lambda)
        model._traces = [th.zeros_like(parameter) for parameter in model._critic_params]
        model._episode_ended = False
        return model  # type: ignore[return-value]

    def _store_transition(
        self,
        replay_buffer: Any,
        buffer_action: np.ndarray,
        new_obs: Any,
        reward: np.ndarray,
        dones: np.ndarray,
        infos: list[dict[str, Any]],
    ) -> None:
        """CAI's, and whether this step ended the episode (the update that follows then clears the traces)."""
        super()._store_transition(replay_buffer, buffer_action, new_obs, reward, dones, infos)
        self._episode_ended = bool(dones[0])

    def _online_critic_step(self, critic_cache: Any, both_values: th.Tensor, td_error: th.Tensor, lr: float) -> None:
        gradient_of_value = th.zeros_like(both_values)
        gradient_of_value[0] = 1.0  # ∂V(s)/∂θ_V: the first row, s (the second is s')
        gradients = self._critic_form.backward(critic_cache, gradient_of_value)[0]
        th._foreach_mul_(self._traces, self.gamma * self.trace_lambda)
        th._foreach_add_(self._traces, gradients)
        self._sgd_step(self._critic_params, tuple(self._traces), lr * float(td_error[0, 0]))
        if self._episode_ended:
            th._foreach_zero_(self._traces)


# What each task's record keeps of the greedy policy: the obstacle task's split by the wall, tracking's catch-up.
MEASURES = {OBSTACLE: anatomy, TRACKING: following}


def run(
    critic: str, task: str, mode: str, seed: int, steps: int, overrides: dict[str, Any], trace_lambda: float = 0.0
) -> dict[str, Any]:
    """Train CAI (the file's entry for ``task`` in ``mode``) with ``critic`` judging its actions; its record.
    A ``trace_lambda`` above 0 gives the state-value critic TD(λ) (:class:`TracedCAI`, thesis mode)."""
    th.set_num_threads(1)
    model = build_model("CAI", task, seed, overrides or None, mode=mode)
    if critic == "action":
        model = QJudgedCAI.from_cai(model)
    elif trace_lambda > 0:
        model = TracedCAI.from_cai(model, trace_lambda)
    start = time.perf_counter()
    model.learn(steps)
    return {
        "critic": critic,
        "task": task,
        "mode": mode,
        "seed": seed,
        "steps": steps,
        "overrides": overrides,
        "settings": recorded_entry("CAI", task, overrides, mode),
        **({"trace_lambda": trace_lambda} if trace_lambda > 0 else {}),
        "seconds": time.perf_counter() - start,
        **MEASURES[task](model),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--critic", nargs="+", default=["state", "action"], choices=["state", "action"])
    parser.add_argument("--task", default=OBSTACLE, choices=sorted(MEASURES))
    parser.add_argument("--mode", default="replay", choices=["thesis", "replay"], help="CAI's file and regime")
    parser.add_argument("--seeds", nargs="+", type=int, default=[101, 102, 103])
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument(
        "--trace-lambda",
        nargs="+",
        type=float,
        default=[0.0],
        help="thesis mode, --critic state: TD(λ) for V, each λ in [0, 1) (0: CAI's TD(0))",
    )
    parser.add_argument(
        "--set", nargs="*", default=[], type=assignment, help="overrides of the mode's file values as key=json"
    )
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("experiments/results/cai-critic-ablation.jsonl"))
    args = parser.parse_args()
    if args.steps < 1:
        parser.error(f"--steps must be a positive number of training steps, got {args.steps}")
    if any(not 0 <= value < 1 for value in args.trace_lambda):
        parser.error(f"--trace-lambda takes numbers in [0, 1), got {args.trace_lambda}")
    if any(args.trace_lambda) and (args.mode != "thesis" or args.critic != ["state"]):
        parser.error("--trace-lambda above 0 needs --mode thesis and --critic state")
    overrides = dict(args.set)

    todo = runs_to_do(
        load(args.out), args.critic, args.seeds, args.trace_lambda, args.task, args.mode, args.steps, overrides
    )
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        futures = [
            pool.submit(run, critic, args.task, args.mode, seed, args.steps, overrides, trace)
            for critic, seed, trace in todo
        ]
        for future in as_completed(futures):
            record = future.result()
            append(args.out, record)
            print(json.dumps(record), flush=True)
    print("| critic | task | mode | settings | seed | score | details |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    records = sorted(load(args.out), key=key)
    scores: dict[tuple, list[float]] = {}
    for r in records:
        task, mode, critic, settings = group(r)
        print(f"| {critic} | {task} | {mode} | {settings} | {r['seed']} | {r['score']:.3f} | {details(r)} |")
        # runs of the same overrides on an earlier file's entry are averaged apart from today's
        ran = (json.dumps(r.get("settings"), sort_keys=True), json.dumps(r["overrides"], sort_keys=True))
        scores.setdefault((*group(r), *ran), []).append(r["score"])
    for (task, mode, critic, settings, used, changes), values in scores.items():
        current = json.loads(used) == recorded_entry("CAI", task, json.loads(changes), mode)
        when = "" if current else " (an earlier entry of the file)"
        print(f"{task} {mode} {critic} {settings}{when}: mean {np.mean(values):.3f} over {len(values)} seeds")


def key(record: dict) -> tuple:
    """A run's identity: a run is redone when any of these differ (records from before ``settings`` lack it)."""
    return (*group(record), record["seed"], record["steps"], json.dumps(record.get("settings"), sort_keys=True))


def runs_to_do(
    records: list[dict],
    critics: list[str],
    seeds: list[int],
    trace_lambdas: list[float],
    task: str,
    mode: str,
    steps: int,
    overrides: dict[str, Any],
) -> list[tuple[str, int, float]]:
    """The (critic, seed, λ) runs not yet among ``records`` with the settings the files give them now."""
    done = {key(r) for r in records}
    planned = {
        "task": task,
        "mode": mode,
        "steps": steps,
        "overrides": overrides,
        "settings": recorded_entry("CAI", task, overrides, mode),
    }
    return [
        (critic, seed, trace)
        for critic in critics
        for trace in trace_lambdas
        for seed in seeds
        if key(planned | {"critic": critic, "seed": seed, "trace_lambda": trace}) not in done
    ]


def group(record: dict) -> tuple[str, str, str, str]:
    """(task, mode, critic, settings) of a record: the runs that differ only by seed. Records from before
    ``--mode`` are replay mode's; a TD(λ) critic's λ (above 0) is one of its settings."""
    settings = json.dumps(record["overrides"], sort_keys=True) if record["overrides"] else ""
    if record.get("trace_lambda", 0) > 0:
        settings = f"{settings} λ={record['trace_lambda']:g}".strip()
    return record["task"], record.get("mode", "replay"), record["critic"], settings


def details(record: dict) -> str:
    """The task's own measures of a record: the wall's share and distances, or tracking's catch-up."""
    if record["task"] == OBSTACLE:
        return (
            f"{100 * record['behind_share']:.0f}% of steps behind the wall, {record['behind_distance']:.2f} from "
            f"the target there, {record['open_distance']:.2f} elsewhere"
        )
    return (
        f"catch-up {record['catch_up']:.1f} steps at {record['speed']:.3f} a step, "
        f"{record['following']:.3f} behind while following"
    )


if __name__ == "__main__":
    main()
