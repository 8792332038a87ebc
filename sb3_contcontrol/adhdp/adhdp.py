"""ADHDP: gradient ascent on the value (Prokhorov and Wunsch 1997; van Hasselt 2005, section 3.4.2)."""

from typing import Any, ClassVar

import numpy as np
import torch as th
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, Schedule
from stable_baselines3.common.utils import polyak_update
from torch import nn
from torch.nn import functional as F

from sb3_contcontrol.adhdp.policies import ADHDPPolicy, MlpPolicy
from sb3_contcontrol.common.closed_form import mse_loss_backward, set_gradients
from sb3_contcontrol.common.off_policy import ThesisOffPolicyAlgorithm
from sb3_contcontrol.common.presets import REPLAY_MODE, THESIS_MODE

ACTOR_GRADIENTS = ("raw", "clipped", "straight_through")


class ADHDP(ThesisOffPolicyAlgorithm):
    """Action Dependent Heuristic Dynamic Programming: an actor that climbs the gradient of a Q critic.

    D. Prokhorov and D. Wunsch, "Adaptive Critic Designs", IEEE TNN 1997;
    H. van Hasselt, "Reinforcement Learning using Continuous Actions", Utrecht 2005, 3.4.2.

    - critic: descend ½ (r + γ (1 - done) Q(s', A(s')) - Q(s, a))², i.e. θ_Q ← θ_Q + α δ ∂Q(s, a)/∂θ_Q
    - actor (eq. 3.5): θ_A ← θ_A + β ∂Q(s, A(s))/∂A(s) · ∂A(s)/∂θ_A

    A(s') in the target is clipped to [-1, 1], as an executed action would be. The actor's output
    layer is the policy's ``actor_output``: ``"tanh"`` by default (as DDPG's), or the thesis's
    ``"linear"`` (``policy_kwargs=dict(actor_output="linear")``), whose output can drift outside
    the action range, where the critic has never seen an action: the divergence the thesis
    describes, and on the tracking task a collapse to a corner action (the ladder in docs/adhdp.md).
    For a linear actor, where the gradient is taken is ``actor_gradient``:

    - ``"raw"`` (the thesis): ∂Q/∂a at A(s) itself.
    - ``"clipped"``: the gradient of Q(s, clip(A(s))), zero for every dimension outside the range.
    - ``"straight_through"``: ∂Q/∂a at clip(A(s)), the action executed, passed to A(s) as if the
      clip were the identity, so an actor beyond a bound is pulled back when the critic prefers
      the inside.

    The thesis's remedy, the *delayed* version, updates the actor with a probability that grows
    over the run: ``ADHDP(..., actor_update_probability="delayed")``.

    Hidden units: in thesis mode tanh (our reading of the thesis, whose copy names none); in
    replay mode ReLU, as DDPG's, unless ``policy_kwargs`` names an ``activation_fn``
    (``replay_activation_fn``): with DDPG's units replay-mode ADHDP learns what DDPG learns (the
    ladder's rung A in docs/adhdp.md).

    Its constructor is :class:`~sb3_contcontrol.common.off_policy.ThesisOffPolicyAlgorithm`'s,
    with the defaults below. Presets: ``ADHDP("MlpPolicy", env, **ADHDP.presets["thesis"])``
    or ``["replay"]``.

    :param policy: the policy model to use (``"MlpPolicy"``)
    :param env: the environment to learn from (if registered in Gym, can be str)
    :param learning_rate: the critic's learning rate α; by default ``"lin_0.001"``, 0.001 decaying
        linearly to 0 over the run (presets: constant)
    :param actor_gradient: where ∂Q/∂a is taken: ``"raw"`` (at A(s), the thesis), ``"clipped"``
        or ``"straight_through"`` (see above)
    :param n_steps: the critic's n-step return; None (the default): 3 in replay mode, 1 (the thesis's
        one-step target, the only one it takes) in thesis mode. The presets give 1
    :param kwargs: the remaining keywords of ThesisOffPolicyAlgorithm (``tensorboard_log``, ``seed``, ...); among them:

        - ``actor_learning_rate``: the actor's learning rate β (None: the same as α)
        - ``online``: thesis mode (one SGD update per step, no replay, no target network) or replay mode
        - ``buffer_size``: size of the replay buffer (replay mode)
        - ``learning_starts``: steps of random actions before learning starts
        - ``batch_size``: minibatch size (replay mode)
        - ``tau``: Polyak coefficient of the target networks, None for none (replay mode)
        - ``gamma``: the discount factor
        - ``train_freq``: update the model every ``train_freq`` steps (replay mode)
        - ``gradient_steps``: gradient steps after each rollout (replay mode)
        - ``exploration``: ``"gaussian"`` (σ = ``exploration_std``), ``"epsilon_greedy"`` or None
        - ``actor_update_probability``: chance that an update moves the actor, or a schedule
            (``"delayed"`` or ``DelayedActorUpdates()`` for the delayed version)
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": MlpPolicy}
    presets: ClassVar[dict[str, dict[str, Any]]] = {
        "thesis": {**THESIS_MODE, "learning_rate": 0.01},
        "replay": {**REPLAY_MODE, "learning_rate": 1e-3},
    }
    # The hidden units in replay mode when policy_kwargs gives none (None: the policy's own, tanh).
    replay_activation_fn: ClassVar[type[nn.Module] | None] = nn.ReLU
    policy: ADHDPPolicy

    def __init__(
        self,
        policy: str | type[ADHDPPolicy],
        env: GymEnv | str,
        learning_rate: float | str | Schedule = "lin_0.001",
        actor_gradient: str = "raw",
        n_steps: int | None = None,
        _init_setup_model: bool = True,
        **kwargs: Any,
    ) -> None:
        if actor_gradient not in ACTOR_GRADIENTS:
            raise ValueError(f"actor_gradient={actor_gradient!r} is unknown: expected one of {ACTOR_GRADIENTS}")
        super().__init__(policy, env, learning_rate, n_steps=n_steps, _init_setup_model=False, **kwargs)
        self.actor_gradient = actor_gradient
        if not self.online and self.replay_activation_fn is not None:
            self.policy_kwargs = {"activation_fn": self.replay_activation_fn, **self.policy_kwargs}
        if _init_setup_model:
            self._setup_model()

    def _policy_q(self, observations: th.Tensor) -> th.Tensor:
        """Q(s, A(s)) as the actor climbs it: with A(s) raw, clipped, or clipped straight-through."""
        actions = self.actor(observations)
        if self.actor_gradient == "clipped":
            actions = actions.clamp(-1.0, 1.0)
        elif self.actor_gradient == "straight_through":
            actions = actions + (actions.clamp(-1.0, 1.0) - actions).detach()
        return self.critic(observations, actions)

    def train(self, gradient_steps: int, batch_size: int = 256) -> None:
        if self.online:
            self._train_online()
            return
        self.policy.set_training_mode(True)
        self._update_optimizer_learning_rates()
        critic_losses, actor_losses, td_errors, actor_updates = [], [], [], []
        # Both networks plain MLPs: the gradients come from their closed forms (as in thesis mode,
        # equal to autograd's bit for bit) and Adam steps with them; otherwise autograd computes them.
        closed_form = self._replay_closed_form
        # A(s') and Q(s', ·) from the target networks, or the networks themselves without them (tau=None).
        next_actor_form = self._actor_target_form or self._actor_form
        next_critic_form = self._critic_target_form or self._critic_form
        for _ in range(gradient_steps):
            self._n_updates += 1
            data = self._sample_replay(batch_size)
            discounts = data.discounts if data.discounts is not None else self.gamma
            with th.no_grad():
                if closed_form:
                    next_output = next_actor_form.mlp.forward(data.next_observations)[0]
                    next_actions = self.actor.from_net_output(next_output).clamp(-1.0, 1.0)
                    next_q = next_critic_form.forward(data.next_observations, next_actions)[0]
                else:
                    actor = self.actor_target if self.actor_target is not None else self.actor
                    critic = self.critic_target if self.critic_target is not None else self.critic
                    next_actions = actor(data.next_observations).clamp(-1.0, 1.0)
                    next_q = critic(data.next_observations, next_actions)
                target = data.rewards + (1 - data.dones) * discounts * next_q
            # Critic: descend ½ mean (r + γ Q(s', A(s')) - Q(s, a))².
            if closed_form:
                with th.no_grad():
                    q_values, critic_cache = self._critic_form.forward(data.observations, data.actions)
                    critic_loss = 0.5 * F.mse_loss(q_values, target)
                    q_grad = mse_loss_backward(0.5, q_values, target)
                    set_gradients(self._critic_params, self._critic_form.backward(critic_cache, q_grad)[0])
            else:
                q_values = self.critic(data.observations, data.actions)
                critic_loss = 0.5 * F.mse_loss(q_values, target)
                self.critic.optimizer.zero_grad()
                critic_loss.backward()
            self.critic.optimizer.step()

            update_actor = self._draw_actor_update()
            if update_actor:
                # Actor: ascend Q(s, A(s)) (eq. 3.5; Interpolating Actors replaces this by eq. 3.7).
                if closed_form:
                    with th.no_grad():
                        actor_loss, actor_grads = self._closed_form_actor_loss(data.observations)
                        set_gradients(self._actor_params, actor_grads)
                else:
                    # Only the actor's optimizer steps: the critic's parameters are left out of this graph,
                    # so backward() computes no gradient for them (the critic's step above zeroed its own).
                    for param in self._critic_params:
                        param.requires_grad_(False)
                    try:
                        actor_loss = self._actor_loss(data.observations)
                        self.actor.optimizer.zero_grad()
                        actor_loss.backward()
                    finally:
                        for param in self._critic_params:
                            param.requires_grad_(True)
                self.actor.optimizer.step()
                actor_losses.append(actor_loss.item())
            if self.critic_target is not None and self.actor_target is not None:
                polyak_update(self._critic_params, self._critic_target_params, self.tau)
                polyak_update(self._actor_params, self._actor_target_params, self.tau)
            critic_losses.append(critic_loss.item())
            if self._log_diagnostics:
                td_errors.append((target - q_values).mean().item())
                actor_updates.append(float(update_actor))

        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/critic_loss", np.mean(critic_losses))
        if actor_losses:
            self.logger.record("train/actor_loss", np.mean(actor_losses))
        if td_errors:
            self.logger.record("train/td_error", np.mean(td_errors))
            self.logger.record("train/actor_update_fraction", np.mean(actor_updates))

    @th.no_grad()
    def _train_online(self) -> None:
        """Thesis mode: one update from this step's transition(s), plain SGD.

        The gradients are the closed form of the networks' backward pass (``common/closed_form.py``,
        equal to autograd's bit for bit), or autograd itself for networks that have none."""
        self._n_updates += 1
        obs_and_next, actions, rewards, bootstrap = self._take_online_transition()
        critic_lr, actor_lr = self._current_learning_rates()
        n = actions.shape[0]
        obs, next_obs = obs_and_next[:n], obs_and_next[n:]

        next_q, _ = self._critic_form.forward(next_obs, self._actor_action(next_obs).clamp(-1.0, 1.0))
        q_value, critic_cache = self._critic_form.forward(obs, actions)
        # δ = r + γ (1 - done) Q(s', A(s')) - Q(s, a)
        td_error = rewards + bootstrap * next_q - q_value
        # Critic: θ_Q ← θ_Q + α δ ∂Q(s, a)/∂θ_Q
        self._sgd_step(self._critic_params, self._critic_form.backward(critic_cache, td_error)[0], critic_lr)

        update_actor = self._draw_actor_update()
        if update_actor:
            # Actor (eq. 3.5): θ_A ← θ_A + β ∂Q(s, A(s))/∂A(s) · ∂A(s)/∂θ_A (Interpolating Actors: eq. 3.7)
            self._sgd_step(self._actor_params, self._actor_directions(obs), actor_lr)
        if self._log_diagnostics:
            self.logger.record_mean("train/td_error", float(td_error.mean()))
            self.logger.record_mean("train/actor_update_fraction", float(update_actor))

    def _dq_da(
        self, observations: th.Tensor, actions: th.Tensor, q_grad: th.Tensor | None = None
    ) -> tuple[th.Tensor, th.Tensor]:
        """Q(s, a) and ∂/∂a of Σ q_grad ⊙ Q(s, a) at the given actions, for each sample (q_grad: ones
        when None, i.e. the gradient of Σ Q over the batch)."""
        q_value, cache = self._critic_form.forward(observations, actions)
        grad = th.ones_like(q_value) if q_grad is None else q_grad
        return q_value, self._critic_form.backward(cache, grad, action_grad=True, params=False)[1]

    def _actor_loss(self, observations: th.Tensor) -> th.Tensor:
        """Replay mode's actor loss (eq. 3.5): ascend Q(s, A(s)); only the actor's optimizer steps."""
        return -self._policy_q(observations).mean()

    def _policy_q_gradients(
        self, observations: th.Tensor, q_grad: th.Tensor | None = None
    ) -> tuple[th.Tensor, tuple[th.Tensor, ...]]:
        """Q(s, A(s)) as the actor climbs it (``_policy_q``) and ∂/∂θ_A of Σ q_grad ⊙ Q(s, A(s)), from the
        closed forms: ∂Q(s, A(s))/∂A(s) · ∂A(s)/∂θ_A, with A(s) raw, clipped or clipped straight-through."""
        policy_actions, actor_cache = self._actor_form.forward(observations)
        if self.actor_gradient == "raw":
            q_value, dq_da = self._dq_da(observations, policy_actions, q_grad)
        else:
            clipped = policy_actions.clamp(-1.0, 1.0)
            if self.actor_gradient == "clipped":  # ClampBackward: no gradient where A(s) is outside [-1, 1]
                inside = (policy_actions >= -1.0).logical_and_(policy_actions <= 1.0)
                q_value, dq_da = self._dq_da(observations, clipped, q_grad)
                dq_da = th.where(inside, dq_da, 0.0)
            else:  # straight-through: Q's gradient at clip(A(s)) passed to A(s) unchanged
                q_value, dq_da = self._dq_da(observations, policy_actions + (clipped - policy_actions), q_grad)
        return q_value, tuple(self._actor_form.backward(actor_cache, dq_da)[0])

    def _closed_form_actor_loss(self, observations: th.Tensor) -> tuple[th.Tensor, tuple[th.Tensor, ...]]:
        """Replay mode's actor loss, -mean Q(s, A(s)), and its gradient from the closed forms (MeanBackward
        and NegBackward give every sample's Q the gradient -1/n)."""
        q_grad = th.full((observations.shape[0], 1), -1.0) / observations.shape[0]
        q_value, grads = self._policy_q_gradients(observations, q_grad)
        return -q_value.mean(), grads

    def _actor_directions(self, observations: th.Tensor) -> tuple[th.Tensor, ...]:
        """Thesis mode's actor step direction (eq. 3.5), ∂Q(s, A(s))/∂A(s) · ∂A(s)/∂θ_A, summed over the envs."""
        if self._actor_form.mlp is None or self._critic_form.mlp is None:
            with th.enable_grad():
                return th.autograd.grad(self._policy_q(observations).sum(), self._actor_params)
        return self._policy_q_gradients(observations)[1]
