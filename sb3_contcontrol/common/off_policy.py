"""The base class the thesis's methods share: SB3's OffPolicyAlgorithm plus the thesis's
exploration, delayed actor updates and online ("thesis mode") learning."""

import math
import warnings
from typing import Any, ClassVar, TypeVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import NStepReplayBuffer, ReplayBuffer
from stable_baselines3.common.noise import ActionNoise
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.type_aliases import (
    GymEnv,
    MaybeCallback,
    ReplayBufferSamples,
    Schedule,
)
from stable_baselines3.common.utils import FloatSchedule, LinearSchedule, update_learning_rate

from sb3_contcontrol.common.closed_form import NetworkForm
from sb3_contcontrol.common.policies import ActorCriticPolicy, is_integer
from sb3_contcontrol.common.schedules import DelayedActorUpdates, ExponentialSchedule

EXPLORATIONS = ("gaussian", "epsilon_greedy")
EXPLORATION_CENTERS = ("clipped", "raw")
# The n-step return of ADHDP's and CAI's plain constructors in replay mode, each chosen on the cart
# pole's tuning seeds: with one-step targets (and a constant rate) ADHDP's policies balanced and then
# lost it, CAI's balanced 1000 steps on 2 of the 10 evaluation seeds (docs/benchmarks.md, "The plain
# constructor"). The presets, the shipped files and thesis mode take 1, the thesis's one-step target.
REPLAY_N_STEPS = 3

SelfThesisAlgorithm = TypeVar("SelfThesisAlgorithm", bound="ThesisOffPolicyAlgorithm")


def all_finite(values: np.ndarray) -> bool:
    """``np.isfinite(values).all()``, at a tenth of its cost for one value (one env, one action dimension)."""
    return math.isfinite(values.flat[0]) if values.size == 1 else bool(np.isfinite(values).all())


class DivergenceError(FloatingPointError, ValueError):
    """A learner's values or parameters became NaN or infinite during ``learn()``: the message names the
    method, the step, the quantity that was not finite, and the parameters that are not.

    It is a ``ValueError`` too, as the environment's refusal of a NaN action was before the check, so code
    that handles that keeps working: rl-zoo3's Optuna objective prunes the trial and the study goes on."""


def linear_schedule(name: str, value: str) -> Schedule:
    """rl-zoo3's ``"lin_<initial value>"`` (a value > 0, decaying linearly to 0 over the run) as SB3's
    ``LinearSchedule``; anything else is refused with a message naming ``name``."""
    try:
        initial = float(value[4:]) if value.startswith("lin_") else math.nan
    except ValueError:
        initial = math.nan
    if math.isfinite(initial) and initial > 0:
        return LinearSchedule(initial, 0.0, 1.0)
    raise ValueError(f"{name}={value!r} is not a schedule: expected 'lin_<initial value>' with a value > 0")


def parse_rate(name: str, value: float | str | Schedule | None, allow_none: bool = False) -> float | Schedule | None:
    """A learning rate as given: a number > 0, a schedule, or rl-zoo3's ``"lin_<initial value>"``
    (decaying linearly to 0 over the run), which becomes SB3's ``LinearSchedule``."""
    if value is None and allow_none:
        return None
    if callable(value):
        return value
    if isinstance(value, str):
        return linear_schedule(name, value)
    if not (isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) and value > 0):
        raise ValueError(f"{name}={value!r} is out of range: expected a number > 0, a schedule or 'lin_<value>'")
    return value


def parse_exploration_std(value: float | str | Schedule) -> float | Schedule:
    """σ of Gaussian exploration as given: a number >= 0, a schedule of the remaining progress, or
    rl-zoo3's ``"lin_<initial value>"`` (decaying linearly to 0 over the run)."""
    if callable(value):
        return value
    if isinstance(value, str):
        return linear_schedule("exploration_std", value)
    if not (isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) and value >= 0):
        raise ValueError(
            f"exploration_std={value!r} is out of range: expected a number >= 0, a schedule or 'lin_<value>'"
        )
    return float(value)


def parse_actor_update_probability(value: float | str | Schedule) -> float | Schedule:
    """A probability in [0, 1], a schedule, or ``"delayed"``: the thesis's :class:`DelayedActorUpdates`."""
    if value == "delayed":
        return DelayedActorUpdates()
    if callable(value):
        return value
    if not (isinstance(value, (int, float)) and not isinstance(value, bool) and 0 <= value <= 1):
        raise ValueError(
            f"actor_update_probability={value!r} is out of range: "
            "expected a probability in [0, 1], a schedule or 'delayed'"
        )
    return value


def check_train_freq(train_freq: Any, gradient_steps: Any) -> tuple[int | tuple[int, str], int]:
    """Refuse at the constructor what SB3 takes there and fails on only in ``learn()``: ``train_freq`` an
    integer >= 1 or a tuple (integer >= 1, "step" or "episode"); ``gradient_steps`` an integer >= -1 (-1: as
    many as the steps collected, 0: no update, as in SB3). Returns both with Python integers, which SB3 needs."""
    frequency, unit = train_freq if isinstance(train_freq, tuple) and len(train_freq) == 2 else (train_freq, "step")
    if not (is_integer(frequency) and frequency >= 1 and unit in ("step", "episode")):
        raise ValueError(
            f"train_freq={train_freq!r} is out of range: expected an integer >= 1 or (integer >= 1, 'step' | 'episode')"
        )
    if not (is_integer(gradient_steps) and gradient_steps >= -1):
        raise ValueError(f"gradient_steps={gradient_steps!r} is out of range: expected an integer >= -1")
    return ((int(frequency), unit) if isinstance(train_freq, tuple) else int(frequency)), int(gradient_steps)


def plain_n_steps(n_steps: int | None, online: bool) -> int:
    """``n_steps`` as given, or for None (ADHDP's, CAI's and Wire Fitting's default) 1 in thesis mode, the thesis's
    one-step target and the only one it takes, and :data:`REPLAY_N_STEPS` in replay mode."""
    if n_steps is None:
        return 1 if online else REPLAY_N_STEPS
    return n_steps


class ThesisOffPolicyAlgorithm(OffPolicyAlgorithm):
    """SB3's off-policy algorithm with what the thesis's four methods share.

    - **Exploration** (thesis 3.3): ``"gaussian"`` adds N(0, σ²) to the greedy action in the
      scaled space [-1, 1]^d (σ fixed, 0.1 in the thesis; ``exploration_std`` may also be a schedule);
      ``"epsilon_greedy"`` takes a uniform random action with probability ε, which decays exponentially from
      ``exploration_initial_eps`` to ``exploration_final_eps`` over ``exploration_fraction`` of
      the run (1 to 0.01 over the whole run in the thesis); None adds nothing. An SB3
      ``action_noise``, if given, is added on top. Executed actions are clipped to [-1, 1].
    - **Delayed actor updates** (3.4.2): each update moves the actor with probability
      ``actor_update_probability`` (a float or a schedule of the remaining progress;
      :class:`~sb3_contcontrol.common.schedules.DelayedActorUpdates` is the thesis's 1 - p(t)).
    - **Two modes.** Thesis mode (``online=True``): after every environment step, one update
      from that step's transition alone (one per env with several envs, applied together), plain
      SGD, no replay buffer, no target network; ``buffer_size``, ``batch_size``, ``tau``,
      ``train_freq`` and ``gradient_steps`` are not used. Replay mode (``online=False``): SB3's
      replay buffer, minibatches, the policy's optimizer (Adam) and, unless ``tau`` is None,
      Polyak-averaged target networks.

    :param policy: the policy model to use
    :param env: the environment to learn from (if registered in Gym, can be str)
    :param learning_rate: the critic's learning rate (α): a float, a schedule or ``"lin_<initial value>"``
    :param actor_learning_rate: the actor's learning rate (β), as ``learning_rate``; None uses ``learning_rate``
    :param online: thesis mode (True) or replay mode (False), see above
    :param buffer_size: size of the replay buffer (replay mode)
    :param learning_starts: steps of uniformly random actions before learning starts
    :param batch_size: minibatch size (replay mode)
    :param tau: Polyak coefficient of the target networks in (0, 1], or None for no target networks (replay mode)
    :param gamma: the discount factor, in [0, 1]
    :param train_freq: update the model every ``train_freq`` steps (replay mode)
    :param gradient_steps: gradient steps after each rollout (replay mode)
    :param exploration: ``"gaussian"``, ``"epsilon_greedy"`` or None
    :param exploration_std: σ of Gaussian exploration in the scaled action space: a number >= 0 (fixed, as
        in the thesis), a schedule of the remaining progress, or ``"lin_<initial value>"`` (decaying linearly to 0)
    :param exploration_center: Gaussian noise is added to ``"clipped"`` clip(A(s)) (the default) or to
        ``"raw"`` A(s), the actor's unclipped output; the sum is clipped either way
    :param exploration_initial_eps: ε at the start of the run, in (0, 1]
    :param exploration_final_eps: ε from ``exploration_fraction`` of the run on, in (0, 1]
    :param exploration_fraction: fraction of the run over which ε decays, in (0, 1]
    :param actor_update_probability: chance that an update moves the actor: a float in [0, 1], a schedule,
        or ``"delayed"`` for :class:`~sb3_contcontrol.common.schedules.DelayedActorUpdates` (the thesis's 1 - p(t))
    :param reward_scale: every reward is multiplied by this before the update (> 0); the value scale of
        the critic. The optimal policy does not change; the env, its Monitor and evaluations see the raw reward
    :param action_noise: an SB3 action noise added after the exploration above
    :param replay_buffer_class: replay buffer class (replay mode)
    :param replay_buffer_kwargs: keyword arguments for the replay buffer
    :param n_steps: n-step returns in replay mode (SB3's ``NStepReplayBuffer``): the target sums n
        discounted rewards before it bootstraps, r_t + γ r_{t+1} + ... + γ^n Q'(s_{t+n}, ...), and stops at a
        terminal state; 1 (the default) is the one-step target of the thesis. Thesis mode takes 1 only. None:
        :func:`plain_n_steps` (the default of ADHDP's, CAI's and Wire Fitting's plain constructors)
    :param optimize_memory_usage: SB3's memory-efficient replay buffer
    :param stats_window_size: episodes averaged in the rollout logs
    :param tensorboard_log: the log location for tensorboard (if None, no logging)
    :param policy_kwargs: additional arguments for the policy
    :param verbose: 0 quiet, 1 info, 2 debug
    :param seed: seed for the pseudo random generators
    :param device: device (cpu, cuda, ...) on which the code should be run
    :param _init_setup_model: whether to build the networks at the creation of the instance
    """

    policy: ActorCriticPolicy
    default_total_timesteps: ClassVar[int] = 100_000
    presets: ClassVar[dict[str, dict[str, Any]]] = {}

    def __init__(
        self,
        policy: str | type[ActorCriticPolicy],
        env: GymEnv | str,
        learning_rate: float | str | Schedule = 1e-3,
        actor_learning_rate: float | str | Schedule | None = None,
        online: bool = False,
        buffer_size: int = 1_000_000,
        learning_starts: int = 100,
        batch_size: int = 256,
        tau: float | None = 0.005,
        gamma: float = 0.99,
        train_freq: int | tuple[int, str] = 1,
        gradient_steps: int = 1,
        exploration: str | None = "gaussian",
        exploration_std: float = 0.1,
        exploration_center: str = "clipped",
        exploration_initial_eps: float = 1.0,
        exploration_final_eps: float = 0.01,
        exploration_fraction: float = 1.0,
        actor_update_probability: float | str | Schedule = 1.0,
        reward_scale: float = 1.0,
        action_noise: ActionNoise | None = None,
        replay_buffer_class: type[ReplayBuffer] | None = None,
        replay_buffer_kwargs: dict[str, Any] | None = None,
        n_steps: int | None = 1,
        optimize_memory_usage: bool = False,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "auto",
        _init_setup_model: bool = True,
    ) -> None:
        learning_rate = parse_rate("learning_rate", learning_rate)
        actor_learning_rate = parse_rate("actor_learning_rate", actor_learning_rate, allow_none=True)
        actor_update_probability = parse_actor_update_probability(actor_update_probability)
        if not (
            isinstance(reward_scale, (int, float))
            and not isinstance(reward_scale, bool)
            and math.isfinite(reward_scale)
            and reward_scale > 0
        ):
            raise ValueError(f"reward_scale={reward_scale!r} is out of range: expected a finite number > 0")
        if not (isinstance(gamma, (int, float)) and 0 <= gamma <= 1):
            raise ValueError(f"gamma={gamma!r} is out of range: expected a number in [0, 1]")
        if tau is not None and not (isinstance(tau, (int, float)) and 0 < tau <= 1):
            raise ValueError(
                f"tau={tau!r} is out of range: expected a number in (0, 1], or None for no target networks"
            )
        if exploration is not None and exploration not in EXPLORATIONS:
            raise ValueError(f"exploration={exploration!r} is unknown: expected one of {EXPLORATIONS} or None")
        if exploration_center not in EXPLORATION_CENTERS:
            raise ValueError(
                f"exploration_center={exploration_center!r} is unknown: expected one of {EXPLORATION_CENTERS}"
            )
        exploration_std = parse_exploration_std(exploration_std)
        n_steps = plain_n_steps(n_steps, online)
        for name, value, least in (
            ("n_steps", n_steps, 1),
            ("buffer_size", buffer_size, 1),
            ("batch_size", batch_size, 1),
            ("learning_starts", learning_starts, 0),
        ):
            if not (is_integer(value) and value >= least):
                raise ValueError(f"{name}={value!r} is out of range: expected an integer >= {least}")
        train_freq, gradient_steps = check_train_freq(train_freq, gradient_steps)
        if online and n_steps != 1:
            raise ValueError(f"n_steps={n_steps!r} needs replay mode: thesis mode (online=True) takes n_steps=1 only")
        for name, value in (
            ("exploration_initial_eps", exploration_initial_eps),
            ("exploration_final_eps", exploration_final_eps),
            ("exploration_fraction", exploration_fraction),
        ):
            if not (isinstance(value, (int, float)) and 0 < value <= 1):
                raise ValueError(f"{name}={value!r} is out of range: expected a number in (0, 1]")
        policy_kwargs = dict(policy_kwargs or {})
        if "use_target_networks" in policy_kwargs:
            raise ValueError("policy_kwargs['use_target_networks'] is set by the algorithm: pass tau (None for none)")
        policy_kwargs["use_target_networks"] = not online and tau is not None

        super().__init__(
            policy,
            env,
            learning_rate,
            buffer_size=1 if online else buffer_size,
            learning_starts=learning_starts,
            batch_size=batch_size,
            tau=1.0 if tau is None else tau,
            gamma=gamma,
            train_freq=1 if online else train_freq,
            gradient_steps=1 if online else gradient_steps,
            action_noise=action_noise,
            replay_buffer_class=replay_buffer_class,
            replay_buffer_kwargs=replay_buffer_kwargs,
            n_steps=n_steps,
            optimize_memory_usage=optimize_memory_usage,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            seed=seed,
            sde_support=False,
            supported_action_spaces=(spaces.Box,),
            support_multi_env=True,
        )
        # SB3 has already refused non-Box and unbounded action spaces, with its own messages.
        self.online = online
        self.actor_learning_rate = actor_learning_rate
        self.exploration = exploration
        self.exploration_std = exploration_std
        self.exploration_center = exploration_center
        self.exploration_initial_eps = float(exploration_initial_eps)
        self.exploration_final_eps = float(exploration_final_eps)
        self.exploration_fraction = float(exploration_fraction)
        self.exploration_rate = self.exploration_initial_eps if exploration == "epsilon_greedy" else 0.0
        self.actor_update_probability = actor_update_probability
        self.reward_scale = float(reward_scale)
        self._online_transition: tuple[np.ndarray, ...] | None = None
        self._log_diagnostics = True  # set at each learn(): see _setup_learn

        if _init_setup_model:
            self._setup_model()

    def _setup_model(self) -> None:
        with warnings.catch_warnings():
            saved_n = self.replay_buffer_kwargs.get("n_steps")
            if self.replay_buffer_class is NStepReplayBuffer and saved_n == self.n_steps:
                # A loaded n-step model: SB3 warns that n_steps is ignored for a given buffer class, but the
                # saved buffer keywords set the same n, so the warning would be wrong.
                warnings.filterwarnings("ignore", message=r"`n_steps=\d+` is ignored", category=UserWarning)
            super()._setup_model()
        self._create_aliases()
        self.actor_lr_schedule = (
            self.lr_schedule if self.actor_learning_rate is None else FloatSchedule(self.actor_learning_rate)
        )
        self.exploration_schedule = ExponentialSchedule(
            self.exploration_initial_eps, self.exploration_final_eps, self.exploration_fraction
        )
        self.actor_update_schedule = FloatSchedule(self.actor_update_probability)
        self.exploration_std_schedule = FloatSchedule(self.exploration_std)
        self._exploration_sigma = self.exploration_std_schedule(self._current_progress_remaining)
        if self.online:
            stateful = (th.nn.modules.batchnorm._BatchNorm, th.nn.modules.dropout._DropoutNd)
            if any(isinstance(module, stateful) for module in self.policy.modules()):
                raise ValueError(
                    "online=True (thesis mode) does not support batch norm or dropout in the policy: "
                    "its update runs the networks in evaluation mode"
                )

    def _create_aliases(self) -> None:
        self.actor = self.policy.actor
        self.critic = self.policy.critic
        self.actor_target = self.policy.actor_target
        self.critic_target = self.policy.critic_target
        self._actor_params = list(self.actor.parameters())
        self._critic_params = list(self.critic.parameters())
        # The targets' parameters, listed once (parameters() walks the modules on every call).
        self._actor_target_params = list(self.actor_target.parameters()) if self.actor_target is not None else []
        self._critic_target_params = list(self.critic_target.parameters()) if self.critic_target is not None else []
        self._create_forms()

    def _create_forms(self) -> None:
        """The forward/backward of the actor and the critic (closed form where there is one), and the
        forward of their target networks in replay mode (None without them)."""
        actor_net = getattr(self.actor, "mu", None)
        self._actor_form = NetworkForm(self.actor, actor_net) if actor_net is not None else None
        self._critic_form = NetworkForm(self.critic, self.critic.value_net)
        target = self.actor_target
        self._actor_target_form = (
            NetworkForm(target, target.mu) if actor_net is not None and target is not None else None
        )
        target = self.critic_target
        self._critic_target_form = NetworkForm(target, target.value_net) if target is not None else None
        # Replay mode takes its gradients from the closed forms when every network it uses has one.
        forms = (self._actor_form, self._critic_form, self._actor_target_form, self._critic_target_form)
        self._replay_closed_form = all(form is None or form.mlp is not None for form in forms)

    def _excluded_save_params(self) -> list[str]:
        return [
            *super()._excluded_save_params(),
            "actor",
            "critic",
            "actor_target",
            "critic_target",
            "_actor_params",
            "_critic_params",
            "_actor_target_params",
            "_critic_target_params",
            "_actor_form",
            "_critic_form",
            "_actor_target_form",
            "_critic_target_form",
            "_replay_closed_form",
            "_online_transition",
        ]

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        return ["policy", "actor.optimizer", "critic.optimizer"], []

    def learn(
        self: SelfThesisAlgorithm,
        total_timesteps: int | None = None,
        callback: MaybeCallback = None,
        log_interval: int = 4,
        tb_log_name: str | None = None,
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfThesisAlgorithm:
        """Train the model; ``total_timesteps`` defaults to ``default_total_timesteps`` (100,000).

        See ``stable_baselines3.common.base_class.BaseAlgorithm.learn`` for the other parameters;
        ``tb_log_name`` defaults to the algorithm's class name.
        """
        return super().learn(
            total_timesteps=self.default_total_timesteps if total_timesteps is None else total_timesteps,
            callback=callback,
            log_interval=log_interval,
            tb_log_name=type(self).__name__ if tb_log_name is None else tb_log_name,
            reset_num_timesteps=reset_num_timesteps,
            progress_bar=progress_bar,
        )

    def _setup_learn(self, *args: Any, **kwargs: Any) -> Any:
        result = super()._setup_learn(*args, **kwargs)
        # The per-update diagnostics beyond SB3's losses (δ's mean, the actor-update fraction,
        # Interpolating Actors' weight entropy, the wires' spread) cost a tensor-to-float conversion or
        # more each update: they are computed when the logger writes somewhere (verbose >= 1,
        # TensorBoard, or a logger set with set_logger), in both modes.
        self._log_diagnostics = bool(self.logger.output_formats)
        self._exploration_sigma = self.exploration_std_schedule(self._current_progress_remaining)
        return result

    # ---- acting -------------------------------------------------------------------------

    def _sample_action(
        self, learning_starts: int, action_noise: ActionNoise | None = None, n_envs: int = 1
    ) -> tuple[np.ndarray, np.ndarray]:
        if self.num_timesteps < learning_starts:
            return super()._sample_action(learning_starts, action_noise, n_envs)
        observation = th.as_tensor(self._last_obs, device=self.device)
        scaled_action = self._exploration_center_action(observation).cpu().numpy()
        if not all_finite(scaled_action):  # before the env sees it
            raise self._divergence("the policy's action", scaled_action)
        if self.exploration == "gaussian" and self._exploration_sigma > 0:
            scaled_action = scaled_action + np.random.normal(0.0, self._exploration_sigma, scaled_action.shape)
        elif self.exploration == "epsilon_greedy":
            explore = np.random.random_sample(n_envs) < self.exploration_rate
            if explore.any():
                scaled_action[explore] = np.random.uniform(-1.0, 1.0, (int(explore.sum()), scaled_action.shape[1]))
        if action_noise is not None:
            scaled_action = scaled_action + action_noise()
        # np.clip(scaled_action, -1, 1) without np.clip's Python wrapper: the same numbers
        executed = np.minimum(np.maximum(scaled_action, -1.0), 1.0).astype(np.float32)
        return self.policy.unscale_action(executed), self._stored_action(scaled_action, executed)

    def _divergence(self, quantity: str, values: np.ndarray) -> DivergenceError:
        """The error for a ``quantity`` found not finite, naming the parameters that are not (looked at only
        now, when something already is)."""
        broken = [name for name, parameter in self.policy.named_parameters() if not th.isfinite(parameter).all()]
        shown = ", ".join(broken[:6]) + (f" and {len(broken) - 6} more" if len(broken) > 6 else "")
        return DivergenceError(
            f"{type(self).__name__} diverged at step {self.num_timesteps}: {quantity} is "
            f"{np.asarray(values).ravel()[:4].tolist()}; "
            + (f"non-finite parameters: {shown}" if broken else "every parameter is still finite")
            + ". Smaller learning rates or a smaller reward_scale keep the updates stable."
        )

    def _stored_action(self, sampled: np.ndarray, executed: np.ndarray) -> np.ndarray:
        """The action the update learns from, in the scaled space: the executed one, clipped to [-1, 1]
        (CAI can keep the sample from before the clip instead)."""
        return executed

    def _actor_action(self, observation: th.Tensor) -> th.Tensor:
        """A(s), unclipped and detached: through the actor's closed form when it has one (the same numbers)."""
        form = self._actor_form
        with th.no_grad():
            if form is not None and form.mlp is not None:
                return self.actor.from_net_output(form.mlp.forward(observation)[0])
            return self.actor(observation)

    def _greedy_scaled_action(self, observation: th.Tensor) -> th.Tensor:
        """clip(A(s)) in the scaled space, as ``policy._predict`` computes it."""
        if self._actor_form is None:  # no actor (Wire Fitting overrides this)
            with th.no_grad():
                return self.policy._predict(observation)
        return self._actor_action(observation).clamp(-1.0, 1.0)

    def _exploration_center_action(self, observation: th.Tensor) -> th.Tensor:
        """What exploration is added to: clip(A(s)), the greedy action, or with ``exploration_center="raw"``
        the actor's unclipped A(s)."""
        if self.exploration_center == "raw" and self._actor_form is not None:
            return self._actor_action(observation)
        return self._greedy_scaled_action(observation)

    def greedy_action(self, observation: np.ndarray) -> np.ndarray:
        """``predict(observation, deterministic=True)[0]`` for one observation of a flat ``Box`` space,
        the same numbers without ``predict``'s per-call checks and conversions (evaluations call it at
        every step). Other observations go through ``predict``.

        :param observation: one observation (not a batch), as the env returns it
        :return: the greedy action in the env's action space
        """
        observation = np.asarray(observation)
        space = self.observation_space
        if not (isinstance(space, spaces.Box) and len(space.shape) == 1 and observation.shape == space.shape):
            return self.predict(observation, deterministic=True)[0]
        self.policy.set_training_mode(False)
        scaled = self._greedy_scaled_action(th.as_tensor(observation.reshape(1, -1), device=self.device))
        action = scaled.cpu().numpy().reshape((-1, *self.action_space.shape))
        return self.policy.unscale_action(action).squeeze(axis=0)

    def _on_step(self) -> None:
        if self.exploration == "epsilon_greedy":
            self.exploration_rate = self.exploration_schedule(self._current_progress_remaining)
            self.logger.record("rollout/exploration_rate", self.exploration_rate)
        elif self.exploration == "gaussian":
            self._exploration_sigma = self.exploration_std_schedule(self._current_progress_remaining)
            self.logger.record("rollout/exploration_std", self._exploration_sigma)

    # ---- thesis mode: the latest transition instead of a replay buffer -------------------
    # SB3's own collect_rollouts runs thesis mode: with train_freq=1 it collects one step, then learn()
    # calls train(), which takes the transition _store_transition kept instead of a buffer's sample.

    def _store_transition(
        self,
        replay_buffer: ReplayBuffer,
        buffer_action: np.ndarray,
        new_obs: np.ndarray | dict[str, np.ndarray],
        reward: np.ndarray,
        dones: np.ndarray,
        infos: list[dict[str, Any]],
    ) -> None:
        if not self.online:
            super()._store_transition(replay_buffer, buffer_action, new_obs, reward, dones, infos)
            return
        # The policy learns from what it sees: observations and rewards as VecNormalize gives them.
        next_obs = new_obs
        terminals = dones.astype(np.float32)
        if dones.any():
            next_obs = np.array(new_obs, copy=True)
            for i in np.flatnonzero(dones):
                if infos[i].get("terminal_observation") is not None:
                    next_obs[i] = infos[i]["terminal_observation"]
                # A time-limit truncation is not terminal: bootstrap through it.
                if infos[i].get("TimeLimit.truncated", False):
                    terminals[i] = 0.0
        self._online_transition = (self._last_obs, buffer_action, reward, next_obs, terminals)
        self._last_obs = new_obs
        if self._vec_normalize_env is not None:
            self._last_original_obs = self._vec_normalize_env.get_original_obs()

    def _take_online_transition(self) -> tuple[th.Tensor, th.Tensor, th.Tensor, th.Tensor]:
        """The latest transition(s) as tensors, each with a batch dimension of n (the number of envs):
        (s and s' stacked, 2n rows), a, r, and the bootstrap factor γ (1 - done)."""
        assert self._online_transition is not None, "no transition collected yet"
        obs, actions, rewards, next_obs, terminals = self._online_transition
        self._online_transition = None
        device = self.device
        return (
            th.as_tensor(np.concatenate((obs, next_obs)), device=device),
            th.as_tensor(actions, device=device),
            th.as_tensor(self.reward_scale * rewards, dtype=th.float32, device=device).view(-1, 1),
            th.as_tensor(self.gamma * (1.0 - terminals), dtype=th.float32, device=device).view(-1, 1),
        )

    def _sample_replay(self, batch_size: int) -> ReplayBufferSamples:
        """Replay mode's minibatch, its rewards multiplied by ``reward_scale``."""
        data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)  # type: ignore[union-attr]
        return data if self.reward_scale == 1.0 else data._replace(rewards=self.reward_scale * data.rewards)

    # ---- pieces of the update rules ------------------------------------------------------

    @staticmethod
    def _sgd_step(params: list[th.Tensor], directions: tuple[th.Tensor, ...], step_size: float) -> None:
        """θ ← θ + step_size · direction, for every parameter at once (plain SGD, thesis mode)."""
        if th.is_grad_enabled():
            with th.no_grad():
                th._foreach_add_(params, directions, alpha=step_size)
        else:  # inside a thesis-mode update, which runs under no_grad
            th._foreach_add_(params, directions, alpha=step_size)

    def _current_learning_rates(self) -> tuple[float, float]:
        """(α, β) at this point of the run, logged as ``train/learning_rate`` and ``train/actor_learning_rate``."""
        progress = self._current_progress_remaining
        critic_lr, actor_lr = self.lr_schedule(progress), self.actor_lr_schedule(progress)
        self.logger.record("train/learning_rate", critic_lr)
        self.logger.record("train/actor_learning_rate", actor_lr)
        return critic_lr, actor_lr

    def _update_optimizer_learning_rates(self) -> None:
        critic_lr, actor_lr = self._current_learning_rates()
        update_learning_rate(self.critic.optimizer, critic_lr)
        update_learning_rate(self.actor.optimizer, actor_lr)

    def _draw_actor_update(self) -> bool:
        """Whether this update moves the actor (the thesis's delayed actor updates)."""
        probability = self.actor_update_schedule(self._current_progress_remaining)
        self.logger.record("train/actor_update_probability", probability)
        return probability >= 1.0 or np.random.random_sample() < probability
