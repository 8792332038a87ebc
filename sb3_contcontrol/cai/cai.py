"""Critic Actor Improvement (CAI), van Hasselt 2005, section 3.4.4; published as CACLA in 2007."""

import math
from typing import Any, ClassVar

import numpy as np
import torch as th
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, Schedule
from stable_baselines3.common.utils import polyak_update
from torch.nn import functional as F

from sb3_contcontrol.cai.policies import CAIPolicy, MlpPolicy
from sb3_contcontrol.common.closed_form import mse_loss_backward, set_gradients
from sb3_contcontrol.common.off_policy import ThesisOffPolicyAlgorithm, all_finite
from sb3_contcontrol.common.presets import REPLAY_MODE, THESIS_MODE

IMPROVE_TOWARD = ("executed", "sampled")


class CAI(ThesisOffPolicyAlgorithm):
    """Critic Actor Improvement: a state-value critic and an actor that moves toward an action
    only when that action turned out better than expected.

    H. van Hasselt, "Reinforcement Learning using Continuous Actions", Utrecht 2005, 3.4.4;
    H. van Hasselt and M. Wiering, "Reinforcement Learning in Continuous Action Spaces", ADPRL 2007 (CACLA).

    With δ = r + γ (1 - done) V(s') - V(s):

    - critic, TD(0) (eq. 3.4): θ_V ← θ_V + α δ ∂V(s)/∂θ_V
    - actor, only if δ > 0:   θ_A ← θ_A + β (a - A(s)) ∂A(s)/∂θ_A

    With ``variance=True`` (CACLA+Var, from the 2007 paper): a running variance of δ,
    var ← (1 - β_v) var + β_v δ² (from var = 1), and the actor update is repeated
    ⌈δ / √var⌉ times (in a minibatch, each sample's actor loss is weighted by that count).
    The variance is updated before the count is taken, so the count is at most ⌈1 / √β_v⌉.

    The a the actor moves toward is the action executed, clipped to the action bounds (the default,
    the rule as written), or with ``improve_toward="sampled"`` the exploration sample before that clip:
    near a bound, clipped targets average inside it, so the actor's greedy action settles short of
    the bound (experiments/cai-tracking.md).

    Takes every keyword of :class:`~sb3_contcontrol.common.off_policy.ThesisOffPolicyAlgorithm`
    (exploration, delayed actor updates, thesis/replay mode) with its defaults; the most used are
    listed below, with CAI's own three. Presets: ``CAI("MlpPolicy", env, **CAI.presets["thesis"])`` or ``["replay"]``.

    :param policy: the policy model to use (``"MlpPolicy"``)
    :param env: the environment to learn from (if registered in Gym, can be str)
    :param learning_rate: the critic's learning rate α; by default ``"lin_0.001"``, 0.001 decaying
        linearly to 0 over the run (presets: constant)
    :param variance: CACLA+Var: repeat (or weight) actor updates by ⌈δ / √var⌉
    :param variance_rate: β_v, the step size of the running variance of δ, in (0, 1]
    :param improve_toward: what the actor moves toward when δ > 0: ``"executed"``, the action the env ran
        (clipped to [-1, 1] in the scaled space), or ``"sampled"``, the exploration sample before the
        clip (it may lie outside [-1, 1]; the actor's output is clipped when executed either way)
    :param n_steps: the critic's n-step return; None (the default): 3 in replay mode, 1 (the thesis's
        one-step target, the only one it takes) in thesis mode. The presets give 1
    :param kwargs: the remaining keywords of ThesisOffPolicyAlgorithm (``exploration``,
        ``exploration_std``, ``actor_update_probability``, ``tensorboard_log``, ``seed``, ...); among them:

        - ``actor_learning_rate``: the actor's learning rate β (None: the same as α)
        - ``online``: thesis mode (one SGD update per step, no replay, no target network) or replay mode
        - ``buffer_size``: size of the replay buffer (replay mode)
        - ``learning_starts``: steps of random actions before learning starts
        - ``batch_size``: minibatch size (replay mode)
        - ``tau``: Polyak coefficient of the critic's target network, None for no target (replay mode)
        - ``gamma``: the discount factor
        - ``train_freq``: update the model every ``train_freq`` steps (replay mode)
        - ``gradient_steps``: gradient steps after each rollout (replay mode)
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": MlpPolicy}
    presets: ClassVar[dict[str, dict[str, Any]]] = {
        "thesis": {**THESIS_MODE, "learning_rate": 0.01},
        "replay": {**REPLAY_MODE, "learning_rate": 1e-3},
    }
    policy: CAIPolicy

    def __init__(
        self,
        policy: str | type[CAIPolicy],
        env: GymEnv | str,
        learning_rate: float | str | Schedule = "lin_0.001",
        variance: bool = False,
        variance_rate: float = 0.001,
        improve_toward: str = "executed",
        n_steps: int | None = None,
        _init_setup_model: bool = True,
        **kwargs: Any,
    ) -> None:
        if not (isinstance(variance_rate, (int, float)) and 0 < variance_rate <= 1):
            raise ValueError(f"variance_rate={variance_rate!r} is out of range: expected a number in (0, 1]")
        if improve_toward not in IMPROVE_TOWARD:
            raise ValueError(f"improve_toward={improve_toward!r} is unknown: expected one of {IMPROVE_TOWARD}")
        # The variance state must exist before the model is set up, so setup waits until it does.
        super().__init__(policy, env, learning_rate, n_steps=n_steps, _init_setup_model=False, **kwargs)
        self.variance = variance
        self.variance_rate = float(variance_rate)
        self.td_error_variance = 1.0
        self.improve_toward = improve_toward
        if _init_setup_model:
            self._setup_model()

    def _stored_action(self, sampled: np.ndarray, executed: np.ndarray) -> np.ndarray:
        """The actor's target a: the executed action, or (``improve_toward="sampled"``) the sample before the clip."""
        return sampled.astype(np.float32) if self.improve_toward == "sampled" else executed

    def _actor_update_counts(self, td_error: np.ndarray) -> np.ndarray:
        """How many times each sample moves the actor: 0 if δ ≤ 0, else 1, or ⌈δ / √var⌉ with ``variance``.

        :raises DivergenceError: when δ is not finite (a NaN δ would leave the actor still, δ > 0 being false,
            and the critic broken without a word)
        """
        if not all_finite(td_error):
            raise self._divergence("the TD error δ", td_error)
        if not self.variance:
            return (td_error > 0).astype(np.float32)
        # CACLA+Var: var ← (1 - β_v) var + β_v δ² (the batch's mean δ²), then ⌈δ / √var⌉ where δ > 0.
        # (one env: δ·δ itself, the same float32 product np.mean(np.square(δ)) gives, at a fraction of its cost)
        mean_square = float(td_error[0] * td_error[0]) if td_error.size == 1 else float(np.mean(np.square(td_error)))
        self.td_error_variance = (1 - self.variance_rate) * self.td_error_variance + self.variance_rate * mean_square
        counts = np.ceil(td_error / math.sqrt(self.td_error_variance))
        return np.where(td_error > 0, counts, 0.0).astype(np.float32)

    def train(self, gradient_steps: int, batch_size: int = 256) -> None:
        if self.online:
            self._train_online()
            return
        self.policy.set_training_mode(True)
        self._update_optimizer_learning_rates()
        critic_losses, actor_losses, td_errors, updated_fractions = [], [], [], []
        # Plain MLPs: the gradients come from their closed forms (as in thesis mode, equal to autograd's
        # bit for bit) and Adam steps with them; otherwise autograd computes them.
        closed_form = self._replay_closed_form
        bootstrap_form = self._critic_target_form or self._critic_form
        for _ in range(gradient_steps):
            self._n_updates += 1
            data = self._sample_replay(batch_size)
            discounts = data.discounts if data.discounts is not None else self.gamma
            with th.no_grad():
                if closed_form:
                    next_values = bootstrap_form.forward(data.next_observations)[0]
                else:
                    bootstrap = self.critic_target if self.critic_target is not None else self.critic
                    next_values = bootstrap(data.next_observations)
                target = data.rewards + (1 - data.dones) * discounts * next_values
            # Critic: the minibatch form of TD(0) (eq. 3.4): descend ½ mean (target - V(s))².
            if closed_form:
                with th.no_grad():
                    values, critic_cache = self._critic_form.forward(data.observations)
                    critic_loss = 0.5 * F.mse_loss(values, target)
                    value_grad = mse_loss_backward(0.5, values, target)
                    set_gradients(self._critic_params, self._critic_form.backward(critic_cache, value_grad)[0])
            else:
                values = self.critic(data.observations)
                critic_loss = 0.5 * F.mse_loss(values, target)
                self.critic.optimizer.zero_grad()
                critic_loss.backward()
            td_error = (target - values).detach()
            self.critic.optimizer.step()

            # Actor: descend ½ mean w |A(s) - a|², w = [δ > 0] (⌈δ/√var⌉ where δ > 0 with variance).
            counts = self._actor_update_counts(td_error.numpy(force=True).ravel())
            update_actor = bool(counts.any()) and self._draw_actor_update()
            if update_actor:
                weights = th.as_tensor(counts, device=self.device).view(-1, 1)
                if closed_form:
                    with th.no_grad():
                        actor_loss = self._closed_form_actor_step(data.observations, data.actions, weights)
                else:
                    squared_error = (self.actor(data.observations) - data.actions).square().sum(dim=1, keepdim=True)
                    actor_loss = 0.5 * (weights * squared_error).mean()
                    self.actor.optimizer.zero_grad()
                    actor_loss.backward()
                self.actor.optimizer.step()
                actor_losses.append(actor_loss.item())
            if self.critic_target is not None:
                polyak_update(self._critic_params, self._critic_target_params, self.tau)
            critic_losses.append(critic_loss.item())
            if self._log_diagnostics:
                td_errors.append(td_error.mean().item())
                updated_fractions.append(float(np.mean(counts > 0)) if update_actor else 0.0)

        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/critic_loss", np.mean(critic_losses))
        if actor_losses:
            self.logger.record("train/actor_loss", np.mean(actor_losses))
        if td_errors:
            self._record_td_statistics(float(np.mean(td_errors)), float(np.mean(updated_fractions)))

    def _closed_form_actor_step(self, observations: th.Tensor, actions: th.Tensor, weights: th.Tensor) -> th.Tensor:
        """Replay mode's actor loss, ½ mean w |A(s) - a|², returned; its gradient, from the actor's closed
        form with autograd's kernels (MeanBackward's 0.5/n, MulBackward's w, PowBackward's 2x), stored for
        the actor's optimizer."""
        policy_actions, actor_cache = self._actor_form.forward(observations)
        error = policy_actions - actions
        actor_loss = 0.5 * (weights * error.square().sum(dim=1, keepdim=True)).mean()
        grad = ((th.tensor(0.5) / observations.shape[0]) * weights).expand_as(error) * (2.0 * error)
        set_gradients(self._actor_params, self._actor_form.backward(actor_cache, grad)[0])
        return actor_loss

    @th.no_grad()
    def _train_online(self) -> None:
        """Thesis mode: one update from this step's transition(s), plain SGD.

        The gradients are the closed form of the networks' backward pass (``common/closed_form.py``,
        equal to autograd's bit for bit), or autograd itself for networks that have none."""
        self._n_updates += 1
        obs_and_next, actions, rewards, bootstrap = self._take_online_transition()
        critic_lr, actor_lr = self._current_learning_rates()
        n = actions.shape[0]
        obs = obs_and_next[:n]

        both_values, critic_cache = self._critic_form.forward(obs_and_next)
        values, next_values = both_values[:n], both_values[n:]
        # δ = r + γ (1 - done) V(s') - V(s)
        td_error = rewards + bootstrap * next_values - values
        td_values = td_error.numpy().ravel()
        counts = self._actor_update_counts(td_values)
        repeats = int(counts.max())
        update_actor = repeats > 0 and self._draw_actor_update()
        # Critic, TD(0) (eq. 3.4): θ_V ← θ_V + α δ ∂V(s)/∂θ_V
        self._online_critic_step(critic_cache, both_values, td_error, critic_lr)
        for repeat in range(repeats if update_actor else 0):
            policy_actions, actor_cache = self._actor_form.forward(obs)
            # Actor, only where δ > 0: θ_A ← θ_A + β (a - A(s)) ∂A(s)/∂θ_A
            actor_direction = actions - policy_actions
            if n > 1:
                actor_direction = actor_direction * th.as_tensor(counts > repeat, device=self.device).view(-1, 1)
            self._sgd_step(self._actor_params, self._actor_form.backward(actor_cache, actor_direction)[0], actor_lr)
        if self._log_diagnostics:
            mean_td_error = float(td_values[0]) if n == 1 else float(td_values.mean())
            updated_fraction = np.count_nonzero(counts) / n if update_actor else 0.0
            self._record_td_statistics(mean_td_error, updated_fraction, True)

    def _online_critic_step(
        self, critic_cache: Any, both_values: th.Tensor, td_error: th.Tensor, critic_lr: float
    ) -> None:
        """Thesis mode's critic step, TD(0): θ_V ← θ_V + α δ ∂V(s)/∂θ_V, from the forward pass over s and s'
        stacked (V(s') is the target: its rows get no gradient)."""
        critic_grad = th.zeros_like(both_values)
        critic_grad[: td_error.shape[0]] = td_error
        self._sgd_step(self._critic_params, self._critic_form.backward(critic_cache, critic_grad)[0], critic_lr)

    def _record_td_statistics(self, td_error: float, updated_fraction: float, mean: bool = False) -> None:
        """Log δ's mean, the fraction of samples that moved the actor and, with variance, var."""
        record = self.logger.record_mean if mean else self.logger.record
        record("train/td_error", td_error)
        record("train/actor_update_fraction", updated_fraction)
        if self.variance:
            self.logger.record("train/td_error_variance", self.td_error_variance)
