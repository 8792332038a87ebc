"""The thesis's cart pole: balance a pole on a cart by a continuous horizontal force.

The dynamics are Barto, Sutton and Anderson's (1983), with Gymnasium's CartPole constants and a
force F = force_mag * a for a in [-1, 1]. The reward (failure signal by default), the observation
scaling and the 1000-step episode are reconstructions: the thesis's chapter 4 is not in the
available copy. Every constant is a constructor keyword.
"""

import math
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .rendering import Canvas
from .validation import check_action, require

REWARD_MODES = ("failure", "survival")


class ThesisCartPoleEnv(gym.Env):
    """Cart pole with a continuous force, integrated by explicit Euler.

    State (x, ẋ, θ, θ̇); θ = 0 is upright. The episode terminates when |x| > x_threshold or
    |θ| > theta_threshold; the registered ``TimeLimit`` truncates it after 1000 steps (20 s).

    Observation: ``(x, ẋ, θ, θ̇) / observation_scale``, about [-1, 1] in the nominal range.

    :param gravity: g, m/s²
    :param cart_mass: m_c, kg
    :param pole_mass: m_p, kg
    :param pole_half_length: l, m (half the pole's length)
    :param force_mag: newtons of force at a = ±1
    :param tau: time step of one Euler step, s
    :param x_threshold: |x| beyond which the cart has failed, m
    :param theta_threshold: |θ| beyond which the pole has fallen, rad (12°)
    :param reset_noise: each state variable starts uniform in [-reset_noise, reset_noise]
    :param observation_scale: divisors of (x, ẋ, θ, θ̇) in the observation
    :param reward_mode: ``"failure"``: -1 on the failing step, 0 otherwise; ``"survival"``: +1 every step
    :param render_mode: None or ``"rgb_array"``
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(
        self,
        gravity: float = 9.8,
        cart_mass: float = 1.0,
        pole_mass: float = 0.1,
        pole_half_length: float = 0.5,
        force_mag: float = 10.0,
        tau: float = 0.02,
        x_threshold: float = 2.4,
        theta_threshold: float = 12 * 2 * math.pi / 360,
        reset_noise: float = 0.05,
        observation_scale: tuple[float, float, float, float] = (2.4, 2.0, 0.2094, 3.0),
        reward_mode: str = "failure",
        render_mode: str | None = None,
    ) -> None:
        for name, value in (
            ("gravity", gravity),
            ("cart_mass", cart_mass),
            ("pole_mass", pole_mass),
            ("pole_half_length", pole_half_length),
            ("force_mag", force_mag),
            ("tau", tau),
            ("x_threshold", x_threshold),
            ("theta_threshold", theta_threshold),
        ):
            require(math.isfinite(value) and value > 0, name, value, "a finite number > 0")
        require(theta_threshold < math.pi / 2, "theta_threshold", theta_threshold, "an angle in (0, pi/2) rad")
        require(math.isfinite(reset_noise) and reset_noise >= 0, "reset_noise", reset_noise, "a number >= 0")
        require(
            reset_noise < min(x_threshold, theta_threshold),
            "reset_noise",
            reset_noise,
            f"less than x_threshold and theta_threshold ({min(x_threshold, theta_threshold)})",
        )
        scale = np.asarray(observation_scale, dtype=np.float64)
        require(
            scale.shape == (4,) and bool(np.all(np.isfinite(scale) & (scale > 0))),
            "observation_scale",
            observation_scale,
            "four finite numbers > 0",
        )
        require(reward_mode in REWARD_MODES, "reward_mode", reward_mode, f"one of {REWARD_MODES}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r} is not supported: use None or 'rgb_array'")

        self.gravity = float(gravity)
        self.cart_mass = float(cart_mass)
        self.pole_mass = float(pole_mass)
        self.pole_half_length = float(pole_half_length)
        self.force_mag = float(force_mag)
        self.tau = float(tau)
        self.x_threshold = float(x_threshold)
        self.theta_threshold = float(theta_threshold)
        self.reset_noise = float(reset_noise)
        self.observation_scale = scale
        self.reward_mode = reward_mode
        self.render_mode = render_mode

        # Positions may exceed the failure thresholds on the failing step: bound them at twice that.
        # Velocities are unbounded in principle; finite bounds keep the env checkers quiet.
        big = np.finfo(np.float32).max
        bound = np.array([2.0, big, 2.0, big], dtype=np.float32)
        self.observation_space = spaces.Box(-bound, bound, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        self.state = np.zeros(4)
        self.balanced_steps = 0

    def _observation(self) -> np.ndarray:
        return (self.state / self.observation_scale).astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self.state = self.np_random.uniform(-self.reset_noise, self.reset_noise, size=4)
        self.balanced_steps = 0
        return self._observation(), {"balanced_steps": 0}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        force = self.force_mag * float(check_action(action, self.action_space.shape)[0])
        x, x_dot, theta, theta_dot = self.state
        total_mass = self.cart_mass + self.pole_mass
        polemass_length = self.pole_mass * self.pole_half_length
        cos_theta, sin_theta = math.cos(theta), math.sin(theta)

        temp = (force + polemass_length * theta_dot**2 * sin_theta) / total_mass
        theta_acc = (self.gravity * sin_theta - cos_theta * temp) / (
            self.pole_half_length * (4.0 / 3.0 - self.pole_mass * cos_theta**2 / total_mass)
        )
        x_acc = temp - polemass_length * theta_acc * cos_theta / total_mass

        # Explicit Euler, every variable from the previous state.
        self.state = np.array(
            [
                x + self.tau * x_dot,
                x_dot + self.tau * x_acc,
                theta + self.tau * theta_dot,
                theta_dot + self.tau * theta_acc,
            ]
        )
        failed = bool(abs(self.state[0]) > self.x_threshold or abs(self.state[2]) > self.theta_threshold)
        if not failed:
            self.balanced_steps += 1
        reward = (-1.0 if failed else 0.0) if self.reward_mode == "failure" else 1.0
        return self._observation(), reward, failed, False, {"balanced_steps": self.balanced_steps}

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        width, height = 600, 400
        world_width = 2 * self.x_threshold * 1.25
        scale = width / world_width
        canvas = Canvas(width, height, background=(250, 250, 250))
        track_y = 300
        canvas.rectangle(0, track_y, width, track_y + 2, (60, 60, 60))
        for edge in (-self.x_threshold, self.x_threshold):
            ex = width / 2 + edge * scale
            canvas.rectangle(ex - 1, track_y - 20, ex + 1, track_y + 10, (200, 60, 60))
        x, _, theta, _ = self.state
        cart_x = width / 2 + x * scale
        cart_w, cart_h = 50, 30
        canvas.rectangle(cart_x - cart_w / 2, track_y - cart_h, cart_x + cart_w / 2, track_y, (40, 40, 40))
        axle_y = track_y - cart_h
        pole_len = 2 * self.pole_half_length * scale
        tip_x, tip_y = cart_x + pole_len * math.sin(theta), axle_y - pole_len * math.cos(theta)
        canvas.line(cart_x, axle_y, tip_x, tip_y, 10, (200, 150, 90))
        canvas.disc(cart_x, axle_y, 5, (80, 80, 200))
        return canvas.frame


class SurvivalReward(gym.RewardWrapper):
    """+1 on every step, whatever the env's reward: ``reward_mode="survival"`` as a wrapper.

    For code that gets the env already made. A configuration file can also say
    ``env_kwargs: {reward_mode: survival}`` (the shipped files do: then SB3's Monitor, and so
    rl-zoo3's evaluations, see the survival reward; a wrapper sits outside the Monitor).
    """

    def reward(self, reward: SupportsFloat) -> float:
        return 1.0
