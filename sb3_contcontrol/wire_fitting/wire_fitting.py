"""Wire Fitting (Baird and Klopf 1993; van Hasselt 2005, section 3.4.1)."""

from typing import Any, ClassVar

import numpy as np
import torch as th
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, Schedule
from stable_baselines3.common.utils import polyak_update, update_learning_rate
from torch.nn import functional as F

from sb3_contcontrol.common.off_policy import ThesisOffPolicyAlgorithm
from sb3_contcontrol.common.presets import REPLAY_MODE, THESIS_MODE
from sb3_contcontrol.wire_fitting.policies import (
    MlpPolicy,
    WireFittingPolicy,
    WireNetwork,
    wire_interpolation_and_backward,
)


class WireFitting(ThesisOffPolicyAlgorithm):
    """Wire Fitting: one network outputs n wires (actions a_i(s) and values q_i(s)) whose
    interpolation is Q(s, a); the greedy action is the best wire's.

    L. Baird and A. Klopf, "Reinforcement learning with high-dimensional, continuous actions", 1993;
    H. van Hasselt, "Reinforcement Learning using Continuous Actions", Utrecht 2005, 3.4.1.

    Learning (eq. 3.1 through the interpolation): with δ = r + γ (1 - done) max_i q_i(s') - Q(s, a),
    θ ← θ + α δ ∂Q(s, a)/∂θ for the parameters of all wire actions and values. The number of
    wires, the smoothing factor c, ε and whether actions and values share a network are the
    policy's: ``policy_kwargs=dict(n_wires=9, smoothing=0.01, interpolation_eps=1e-6, share_network=True)``.

    There is no separate actor, so ``actor_learning_rate`` and ``actor_update_probability`` do
    not apply. Otherwise the constructor is
    :class:`~sb3_contcontrol.common.off_policy.ThesisOffPolicyAlgorithm`'s (exploration, thesis or
    replay mode). Presets: ``WireFitting("MlpPolicy", env, **WireFitting.presets["thesis"])`` or ``["replay"]``.

    :param policy: the policy model to use (``"MlpPolicy"``)
    :param env: the environment to learn from (if registered in Gym, can be str)
    :param learning_rate: the learning rate α of the wire network; by default ``"lin_0.001"``, 0.001 decaying
        linearly to 0 over the run (presets: constant)
    :param online: thesis mode (one SGD update per step, no replay, no target network) or replay mode
    :param advantage_scaling: k in (0, 1]: 1 is Q-learning's target, k < 1 advantage learning (see ``_target``)
    :param online_target_tau: thesis mode only: bootstrap from a target copy of the wire network, Polyak-averaged
        at this rate after every update (None: from the network itself, as the thesis)
    :param n_steps: the n-step return of the target; None (the default): 3 in replay mode, 1 (the thesis's
        one-step target, the only one it takes) in thesis mode. The presets give 1
    :param td_error_clip: None (the default, as the thesis) or c > 0: each update uses clip(δ, -c, c) in place
        of δ, so one surprising transition moves the wires at most as far as a TD error of c would (in replay
        mode: the Huber loss with threshold c in place of the squared error, the same gradient)
    :param kwargs: the remaining keywords of ThesisOffPolicyAlgorithm (``buffer_size``, ``batch_size``,
        ``tau``, ``gamma``, ``exploration``, ``exploration_std``, ``tensorboard_log``, ``seed``, ...)
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": MlpPolicy}
    presets: ClassVar[dict[str, dict[str, Any]]] = {
        "thesis": {**THESIS_MODE, "learning_rate": 0.01},
        "replay": {**REPLAY_MODE, "learning_rate": 1e-3},
    }
    policy: WireFittingPolicy
    q_net: WireNetwork
    q_net_target: WireNetwork | None

    def __init__(
        self,
        policy: str | type[WireFittingPolicy],
        env: GymEnv | str,
        learning_rate: float | str | Schedule = "lin_0.001",
        online: bool = False,
        advantage_scaling: float = 1.0,
        online_target_tau: float | None = None,
        n_steps: int | None = None,
        td_error_clip: float | None = None,
        _init_setup_model: bool = True,
        **kwargs: Any,
    ) -> None:
        for name, inert in (("actor_learning_rate", None), ("actor_update_probability", 1.0)):
            if kwargs.get(name, inert) != inert:
                raise ValueError(f"{name}={kwargs[name]!r} does not apply: Wire Fitting has no separate actor")
        if not (isinstance(advantage_scaling, (int, float)) and 0 < advantage_scaling <= 1):
            raise ValueError(f"advantage_scaling={advantage_scaling!r} is out of range: expected a number in (0, 1]")
        if online_target_tau is not None and not (
            isinstance(online_target_tau, (int, float)) and 0 < online_target_tau <= 1
        ):
            raise ValueError(
                f"online_target_tau={online_target_tau!r} is out of range: expected a number in (0, 1] or None"
            )
        if td_error_clip is not None and not (
            isinstance(td_error_clip, (int, float)) and not isinstance(td_error_clip, bool) and td_error_clip > 0
        ):
            raise ValueError(f"td_error_clip={td_error_clip!r} is out of range: expected a positive number or None")
        super().__init__(policy, env, learning_rate, online=online, n_steps=n_steps, _init_setup_model=False, **kwargs)
        self.advantage_scaling = float(advantage_scaling)
        self.td_error_clip = None if td_error_clip is None else float(td_error_clip)
        self.online_target_tau = online_target_tau
        if online and online_target_tau is not None:
            self.policy_kwargs["use_target_networks"] = True  # thesis mode, bootstrapping from a target copy
        if _init_setup_model:
            self._setup_model()

    def _target(self, rewards: th.Tensor, bootstrap: th.Tensor, values: th.Tensor, next_values: th.Tensor) -> th.Tensor:
        """The learning target from the wire values of s and s' (detached), bootstrap = γ (1 - done).

        Q-learning (k = 1): r + γ (1 - done) max_i q_i(s'). Advantage learning (Baird 1995; used with
        wire fitting by Gaskett, Wettergreen and Zelinsky 1999), k = ``advantage_scaling`` < 1:
        max_i q_i(s) + (r + γ (1 - done) max_i q_i(s') - max_i q_i(s)) / k, which widens the gaps
        between the values of good and poor actions by 1/k.
        """
        q_target = rewards + bootstrap * next_values.max(dim=1, keepdim=True).values
        if self.advantage_scaling == 1.0:
            return q_target
        best = values.max(dim=1, keepdim=True).values
        return best + (q_target - best) / self.advantage_scaling

    def _clipped(self, td_error: th.Tensor) -> th.Tensor:
        """δ as the update uses it: clip(δ, -c, c) with ``td_error_clip`` = c, else δ itself."""
        if self.td_error_clip is None:
            return td_error
        return td_error.clamp(-self.td_error_clip, self.td_error_clip)

    def _create_aliases(self) -> None:
        self.q_net = self.policy.q_net
        self.q_net_target = self.policy.q_net_target
        self._q_params = list(self.q_net.parameters())
        self._q_target_params = list(self.q_net_target.parameters()) if self.q_net_target is not None else []
        self._actor_form = None  # no actor: the greedy action is the best wire's
        self._wire_forms = self.q_net.closed_forms()

    def _excluded_save_params(self) -> list[str]:
        excluded = ["q_net", "q_net_target", "_q_params", "_q_target_params", "_wire_forms"]
        return [*super()._excluded_save_params(), *excluded]

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        return ["policy", "q_net.optimizer"], []

    def _update_optimizer_learning_rates(self) -> None:
        learning_rate = self.lr_schedule(self._current_progress_remaining)
        update_learning_rate(self.q_net.optimizer, learning_rate)
        self.logger.record("train/learning_rate", learning_rate)

    def _record_wires(self, wire_values: th.Tensor, record: Any) -> None:
        """Log the greedy wire's index and the spread max_i q_i - min_i q_i of the wire values (in NumPy:
        for a handful of numbers a step it costs a fraction of the torch operations)."""
        values = wire_values.detach().cpu().numpy()
        n = values.shape[0]
        record("train/greedy_wire", float(values.argmax(axis=1).sum()) / n)
        record("train/wire_value_spread", float((values.max(axis=1) - values.min(axis=1)).sum()) / n)

    def train(self, gradient_steps: int, batch_size: int = 256) -> None:
        if self.online:
            self._train_online()
            return
        self.policy.set_training_mode(True)
        self._update_optimizer_learning_rates()
        losses, td_errors = [], []
        for _ in range(gradient_steps):
            self._n_updates += 1
            data = self._sample_replay(batch_size)
            discounts = data.discounts if data.discounts is not None else self.gamma
            wire_actions, wire_values = self.q_net(data.observations)
            with th.no_grad():
                network = self.q_net_target if self.q_net_target is not None else self.q_net
                _, next_wire_values = network(data.next_observations)
                # r + γ (1 - done) max_i q_i(s'): the best wire is the interpolation's maximum.
                target = self._target(data.rewards, (1 - data.dones) * discounts, wire_values, next_wire_values)
            q_values = self.q_net.interpolate(wire_actions, wire_values, data.actions)
            # Descend ½ mean (target - Q(s, a))² with respect to every wire's action and value (with
            # td_error_clip: the Huber loss, whose gradient is the clipped δ).
            if self.td_error_clip is None:
                loss = 0.5 * F.mse_loss(q_values, target)
            else:
                loss = F.huber_loss(q_values, target, delta=self.td_error_clip)
            self.q_net.optimizer.zero_grad()
            loss.backward()
            self.q_net.optimizer.step()
            if self.q_net_target is not None:
                polyak_update(self._q_params, self._q_target_params, self.tau)
            losses.append(loss.item())
            if self._log_diagnostics:
                td_errors.append((target - q_values).mean().item())

        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/loss", np.mean(losses))
        if td_errors:
            self.logger.record("train/td_error", np.mean(td_errors))
            self._record_wires(wire_values, self.logger.record)

    @th.no_grad()
    def _train_online(self) -> None:
        """Thesis mode: one update from this step's transition(s), plain SGD.

        The gradient is the closed form of the interpolation and the network (equal to autograd's bit
        for bit, tests/test_closed_form.py), or autograd itself for networks that have none."""
        self._n_updates += 1
        obs_and_next, actions, rewards, bootstrap = self._take_online_transition()
        learning_rate = self.lr_schedule(self._current_progress_remaining)
        self.logger.record("train/learning_rate", learning_rate)
        n = actions.shape[0]
        if self._wire_forms is None:
            with th.enable_grad():
                self._train_online_autograd(obs_and_next, actions, rewards, bootstrap, learning_rate)
            return
        q_net = self.q_net
        wire_actions, wire_values, cache = q_net.closed_form_wires(self._wire_forms, obs_and_next)
        q_value, interpolation_backward = wire_interpolation_and_backward(
            wire_actions[:n], wire_values[:n], actions, q_net.smoothing, q_net.interpolation_eps,
            q_net.relative_smoothing,
        )  # fmt: skip
        next_values = wire_values[n:]
        if self.q_net_target is not None:
            next_values = self.q_net_target(obs_and_next[n:])[1]
        # δ = r + γ (1 - done) max_i q_i(s') - Q(s, a)  (or advantage learning's target, see _target)
        td_error = self._target(rewards, bootstrap, wire_values[:n], next_values) - q_value
        # θ ← θ + α δ ∂Q(s, a)/∂θ (eq. 3.1), through the interpolation to all wires (s' rows: no gradient)
        grad_actions, grad_values = th.zeros_like(wire_actions), th.zeros_like(wire_values)
        grad_actions[:n], grad_values[:n] = interpolation_backward(self._clipped(td_error))
        directions = q_net.closed_form_backward(self._wire_forms, cache, grad_actions, grad_values)
        self._sgd_step(self._q_params, directions, learning_rate)
        if self.q_net_target is not None:
            polyak_update(self._q_params, self._q_target_params, self.online_target_tau)
        if self._log_diagnostics:
            self.logger.record_mean("train/td_error", float(td_error.mean()))
            self._record_wires(wire_values[:n], self.logger.record_mean)

    def _train_online_autograd(
        self,
        obs_and_next: th.Tensor,
        actions: th.Tensor,
        rewards: th.Tensor,
        bootstrap: th.Tensor,
        learning_rate: float,
    ) -> None:
        """:meth:`_train_online` through autograd, for a network without a closed form."""
        n = actions.shape[0]
        wire_actions, wire_values = self.q_net(obs_and_next)
        q_value = self.q_net.interpolate(wire_actions[:n], wire_values[:n], actions)
        next_values = wire_values[n:].detach()
        if self.q_net_target is not None:
            with th.no_grad():
                next_values = self.q_net_target(obs_and_next[n:])[1]
        td_error = self._target(rewards, bootstrap, wire_values[:n].detach(), next_values) - q_value.detach()
        directions = th.autograd.grad(q_value, self._q_params, grad_outputs=self._clipped(td_error))
        self._sgd_step(self._q_params, directions, learning_rate)
        if self.q_net_target is not None:
            polyak_update(self._q_params, self._q_target_params, self.online_target_tau)
        self.logger.record_mean("train/td_error", float(td_error.mean()))
        self._record_wires(wire_values[:n], self.logger.record_mean)

    def _greedy_scaled_action(self, observation: th.Tensor) -> th.Tensor:
        """The greedy action, the best wire's, through the closed form when there is one (the same numbers)."""
        if self._wire_forms is None:
            return super()._greedy_scaled_action(observation)
        with th.no_grad():
            wire_actions, wire_values, _ = self.q_net.closed_form_wires(self._wire_forms, observation)
        best = wire_values.argmax(dim=1)
        return wire_actions[th.arange(wire_actions.shape[0], device=wire_actions.device), best]
