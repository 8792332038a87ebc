"""Interpolating Actors (van Hasselt 2005, section 3.4.3)."""

from typing import Any, ClassVar

import numpy as np
import torch as th
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, Schedule

from sb3_contcontrol.adhdp.adhdp import ADHDP
from sb3_contcontrol.interpolating_actors.policies import InterpolatingActor, InterpolatingActorsPolicy, MlpPolicy

ACTOR_RULES = ("normalized", "gradient")


class InterpolatingActors(ADHDP):
    """Interpolating Actors: per action dimension, the actor's outputs y_1..y_n weight n fixed
    action values v_i spread over [-1, 1], A(s) = Σ_i f(y_i) v_i / Σ_j f(y_j); a Q(s, a) critic
    learns as ADHDP's does, and the actor climbs it.

    H. van Hasselt, "Reinforcement Learning using Continuous Actions", Utrecht 2005, 3.4.3.

    - critic: descend ½ (r + γ (1 - done) Q(s', A(s')) - Q(s, a))² (as ADHDP)
    - actor, ``actor_rule="normalized"`` (eq. 3.7, the thesis's rule): with
      target_j = f(y_j) + ∂Q(s, A(s))/∂f(y_j) (clamped at ``min_target`` > 0) and
      target_scaled_j = target_j / Σ_k target_k,
      θ_A ← θ_A + β Σ_j (target_scaled_j - f(y_j)) f'(y_j) ∂y_j/∂θ_A, which pulls Σ_j f(y_j) toward 1
    - actor, ``actor_rule="gradient"`` (eq. 3.6, the default): gradient ascent on Q(s, A(s)) through the
      normalisation. It is the default because it learns where eq. 3.7 does not: with every other default,
      on the cart pole's failure signal, 1000 balanced steps on seeds 0-2 against eq. 3.7's 128 (docs/benchmarks.md,
      "The plain constructor"); the thesis-mode studies chose eq. 3.6 on both tracking tasks too.

    The number of points per dimension and f are the policy's:
    ``policy_kwargs=dict(interpolation_points=3, weight_function="exp")``. The delayed version:
    ``actor_update_probability=DelayedActorUpdates()``. Presets as ADHDP's:
    ``InterpolatingActors("MlpPolicy", env, **InterpolatingActors.presets["thesis"])`` or ``["replay"]``.

    :param policy: the policy model to use (``"MlpPolicy"``)
    :param env: the environment to learn from (if registered in Gym, can be str)
    :param learning_rate: the critic's learning rate α
    :param actor_learning_rate: the actor's learning rate β (None: the same as α)
    :param online: thesis mode (one SGD update per step, no replay, no target network) or replay mode
    :param actor_rule: ``"gradient"`` (eq. 3.6) or the thesis's ``"normalized"`` (eq. 3.7)
    :param min_target: the floor of the unscaled targets f(y_j) + ∂Q/∂f(y_j) of eq. 3.7 (> 0), so they stay positive
    :param n_steps: n-step returns in replay mode; 1, the thesis's one-step target, by default (unlike ADHDP's
        plain constructor, whose 3 was chosen for ADHDP alone)
    :param kwargs: the remaining keywords of ThesisOffPolicyAlgorithm (``buffer_size``, ``batch_size``,
        ``tau``, ``gamma``, ``exploration``, ``actor_update_probability``, ``tensorboard_log``, ``seed``, ...)
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": MlpPolicy}
    presets: ClassVar[dict[str, dict[str, Any]]] = ADHDP.presets
    replay_activation_fn = None  # tanh hidden units in both modes (the plain constructor learns with them)
    policy: InterpolatingActorsPolicy
    actor: InterpolatingActor

    def __init__(
        self,
        policy: str | type[InterpolatingActorsPolicy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 1e-3,
        actor_learning_rate: float | Schedule | None = None,
        online: bool = False,
        actor_rule: str = "gradient",
        min_target: float = 1e-6,
        n_steps: int = 1,
        **kwargs: Any,
    ) -> None:
        if kwargs.get("actor_gradient", "raw") != "raw":
            raise ValueError("actor_gradient does not apply: Interpolating Actors' action is always inside the range")
        if actor_rule not in ACTOR_RULES:
            raise ValueError(f"actor_rule={actor_rule!r} is unknown: expected one of {ACTOR_RULES}")
        if not (isinstance(min_target, (int, float)) and 0 < min_target < float("inf")):
            raise ValueError(f"min_target={min_target!r} is out of range: expected a number > 0")
        self.actor_rule = actor_rule
        self.min_target = float(min_target)
        super().__init__(
            policy,
            env,
            learning_rate,
            actor_learning_rate=actor_learning_rate,
            online=online,
            n_steps=n_steps,
            **kwargs,
        )

    def _scaled_targets(self, observations: th.Tensor, f_y: th.Tensor) -> th.Tensor:
        """target_scaled_j = target_j / Σ_k target_k, target_j = f(y_j) + ∂Q(s, A(s))/∂f(y_j) (eq. 3.7)."""
        weights = f_y.detach().requires_grad_(True)
        policy_q = self.critic(observations, self.actor.interpolate(weights))
        (dq_df,) = th.autograd.grad(policy_q.sum(), weights)
        return self._scale_targets(weights.detach(), dq_df)

    def _scale_targets(self, f_y: th.Tensor, dq_df: th.Tensor) -> th.Tensor:
        """Eq. 3.7's target_scaled_j from f(y_j) and ∂Q(s, A(s))/∂f(y_j) (the floor ``min_target`` first)."""
        targets = (f_y + dq_df).clamp_min(self.min_target)
        return targets / targets.sum(dim=2, keepdim=True)

    def _closed_form_weights(self, observations: th.Tensor) -> tuple[th.Tensor, th.Tensor, Any]:
        """The actor's outputs y (batch, action_dim, points), f(y) and the closed form's cache (logs the weights)."""
        y, actor_cache = self._actor_form.forward(observations)
        y = y.view(-1, self.actor.action_dim, self.actor.interpolation_points)
        f_y = self.actor.f(y)
        if self._log_diagnostics:
            self._record_weights(f_y)
        return y, f_y, actor_cache

    def _record_weights(self, f_y: th.Tensor) -> None:
        """Log the entropy of the interpolation weights o and Σ_j f(y_j), averaged over the action dimensions
        (in NumPy: for a handful of numbers a step it costs a fraction of the torch operations)."""
        f = f_y.detach().cpu().numpy()
        sums = f.sum(axis=2, keepdims=True)
        weights = f / sums
        entropy = -(weights * np.log(np.maximum(weights, 1e-12))).sum(axis=2)
        self.logger.record_mean("train/weight_entropy", float(entropy.sum()) / entropy.size)
        self.logger.record_mean("train/sum_f_y", float(sums.sum()) / sums.size)

    def _actor_loss(self, observations: th.Tensor) -> th.Tensor:
        """Replay mode's actor loss: eq. 3.7 as ½ Σ_j (f(y_j) - target_scaled_j)², or eq. 3.6 as -Q(s, A(s))."""
        f_y = self.actor.f(self.actor.outputs(observations))
        if self._log_diagnostics:
            self._record_weights(f_y)
        if self.actor_rule == "gradient":
            return -self.critic(observations, self.actor.interpolate(f_y)).mean()
        scaled_targets = self._scaled_targets(observations, f_y)
        return 0.5 * ((f_y - scaled_targets) ** 2).sum(dim=(1, 2)).mean()

    def _actor_directions(self, observations: th.Tensor) -> tuple[th.Tensor, ...]:
        """Thesis mode's actor step direction, summed over the envs."""
        if self._actor_form.mlp is not None and self._critic_form.mlp is not None:
            return self._closed_form_actor_directions(observations)
        with th.enable_grad():  # the thesis-mode update runs under no_grad
            return self._autograd_actor_directions(observations)

    def _autograd_actor_directions(self, observations: th.Tensor) -> tuple[th.Tensor, ...]:
        f_y = self.actor.f(self.actor.outputs(observations))
        if self._log_diagnostics:
            self._record_weights(f_y)
        if self.actor_rule == "gradient":
            # eq. 3.6: ∂Q(s, A(s))/∂θ_A through the normalisation o_i = f(y_i) / Σ_j f(y_j)
            policy_q = self.critic(observations, self.actor.interpolate(f_y))
            return th.autograd.grad(policy_q.sum(), self._actor_params)
        # eq. 3.7: Σ_j (target_scaled_j - f(y_j)) f'(y_j) ∂y_j/∂θ_A
        scaled_targets = self._scaled_targets(observations, f_y)
        return th.autograd.grad(f_y, self._actor_params, grad_outputs=scaled_targets - f_y.detach())

    def _closed_form_actor_directions(self, observations: th.Tensor) -> tuple[th.Tensor, ...]:
        """The same directions as the autograd path above, from the closed forms of the networks and of
        the interpolation (equal bit for bit; tests/test_closed_form.py)."""
        y, f_y, actor_cache = self._closed_form_weights(observations)
        actor = self.actor
        # ∂Q(s, A(s))/∂f(y_j), through A = Σ_i f(y_i) v_i / Σ_j f(y_j)
        dq_da = self._dq_da(observations, actor.interpolate(f_y))[1]
        dq_df = interpolation_backward(f_y, actor.action_values, dq_da)
        # eq. 3.6: ∂Q/∂f(y_j) itself; eq. 3.7: target_scaled_j - f(y_j), target_j = f(y_j) + ∂Q/∂f(y_j)
        direction = dq_df if self.actor_rule == "gradient" else self._scale_targets(f_y, dq_df) - f_y
        grad_y = weight_function_backward(y, f_y, direction, actor.weight_function)
        return tuple(self._actor_form.backward(actor_cache, grad_y.reshape(y.shape[0], -1))[0])

    def _closed_form_actor_loss(self, observations: th.Tensor) -> tuple[th.Tensor, tuple[th.Tensor, ...]]:
        """Replay mode's actor loss (``_actor_loss``) and its gradient, from the closed forms, with the
        kernels autograd's backward functions use (MeanBackward's 1/n, PowBackward's 2x, ExpBackward, ...)."""
        y, f_y, actor_cache = self._closed_form_weights(observations)
        actor, n = self.actor, observations.shape[0]
        if self.actor_rule == "gradient":  # eq. 3.6: -mean Q(s, A(s)) through the normalisation
            q_value, dq_da = self._dq_da(observations, actor.interpolate(f_y), th.full((n, 1), -1.0) / n)
            loss, grad_f = -q_value.mean(), interpolation_backward(f_y, actor.action_values, dq_da)
        else:  # eq. 3.7: ½ mean Σ_j (f(y_j) - target_scaled_j)²
            dq_df = interpolation_backward(
                f_y, actor.action_values, self._dq_da(observations, actor.interpolate(f_y))[1]
            )
            error = f_y - self._scale_targets(f_y, dq_df)
            loss = 0.5 * (error**2).sum(dim=(1, 2)).mean()
            grad_f = (th.tensor(0.5) / n) * (2.0 * error)
        grad_y = weight_function_backward(y, f_y, grad_f, actor.weight_function)
        return loss, tuple(self._actor_form.backward(actor_cache, grad_y.reshape(n, -1))[0])


def interpolation_backward(f_y: th.Tensor, values: th.Tensor, grad: th.Tensor) -> th.Tensor:
    """∂/∂f(y) of Σ grad ⊙ A, A = Σ_i f(y_i) v_i / Σ_j f(y_j), with autograd's kernels (DivBackward,
    SumBackward, MulBackward): ∂A/∂f(y_j) = (v_j - A) / Σ_k f(y_k)."""
    numerator, denominator = (f_y * values).sum(dim=2), f_y.sum(dim=2)
    grad_numerator = grad / denominator
    grad_denominator = -grad * ((numerator / denominator) / denominator)
    return grad_numerator.unsqueeze(2).expand(f_y.shape) * values + grad_denominator.unsqueeze(2).expand(f_y.shape)


def weight_function_backward(y: th.Tensor, f_y: th.Tensor, grad: th.Tensor, name: str) -> th.Tensor:
    """∂/∂y of Σ grad ⊙ f(y): f' = e^y = f(y) for exp (ExpBackward), 2y for y·y (MulBackward, both factors)."""
    if name == "exp":
        return grad * f_y
    return grad * y + grad * y
