"""The thesis's tracking tasks: follow a target that moves along a circle, with or without a wall.

Reconstructed: the thesis's chapter 4 (the experiments' constants) is not in the available
copy, so the room, the circle, the speeds and the wall below are chosen to match its
description and the 2007 follow-up paper. Every constant is a constructor keyword.
"""

from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .rendering import Canvas
from .validation import check_action, require

# The obstacle of ThesisTrackingObstacle-v0, (x_min, x_max, y_min, y_max): an open rectangle.
THESIS_OBSTACLE = (4.0, 9.0, 5.0, 6.0)


class ThesisTrackingEnv(gym.Env):
    """An agent in a square room follows a target moving counter-clockwise along a circle.

    Each step the agent moves by ``max_step * a`` (``a`` clipped to [-1, 1]^2; the new position
    is clipped to the room), then the target advances ``target_angular_step`` radians. The reward
    is minus the distance between them after both moved. With an ``obstacle``, a move whose end
    point lies inside it is cancelled (the agent stays put, ``info["blocked"]`` is True); the
    target passes through the obstacle.

    Observation: ``(p_x, p_y, t_x, t_y) / (room_size / 2) - 1``, each in [-1, 1].
    Episodes are cut at 300 steps by the registered ``TimeLimit`` (truncation, never termination).

    :param room_size: side of the square room [0, room_size]^2
    :param target_center: centre of the target's circle
    :param target_radius: radius of the target's circle
    :param target_angular_step: radians the target advances each step (0.025 rad = 0.1 per step at radius 4)
    :param max_step: largest move of the agent per axis and step
    :param obstacle: ``(x_min, x_max, y_min, y_max)`` of a wall inside the room, or None
    :param render_mode: None or ``"rgb_array"``
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        room_size: float = 10.0,
        target_center: tuple[float, float] = (4.5, 4.5),
        target_radius: float = 4.0,
        target_angular_step: float = 0.025,
        max_step: float = 0.25,
        obstacle: tuple[float, float, float, float] | None = None,
        render_mode: str | None = None,
    ) -> None:
        require(np.isfinite(room_size) and room_size > 0, "room_size", room_size, "a finite number > 0")
        center = np.asarray(target_center, dtype=np.float64)
        require(center.shape == (2,), "target_center", target_center, "a pair (x, y)")
        require(np.isfinite(target_radius) and target_radius >= 0, "target_radius", target_radius, "a number >= 0")
        require(
            bool(np.all(center - target_radius >= 0) and np.all(center + target_radius <= room_size)),
            "target_center",
            target_center,
            f"a centre whose circle of radius {target_radius} lies inside the room [0, {room_size}]^2",
        )
        require(np.isfinite(target_angular_step), "target_angular_step", target_angular_step, "a finite number")
        require(
            np.isfinite(max_step) and 0 < max_step < room_size, "max_step", max_step, f"a number in (0, {room_size})"
        )
        if obstacle is not None:
            box = np.asarray(obstacle, dtype=np.float64)
            accepted = f"(x_min, x_max, y_min, y_max) with 0 <= x_min < x_max <= {room_size}, same for y"
            require(box.shape == (4,), "obstacle", obstacle, accepted)
            x_min, x_max, y_min, y_max = box
            require(0 <= x_min < x_max <= room_size and 0 <= y_min < y_max <= room_size, "obstacle", obstacle, accepted)
            require(
                (x_max - x_min) * (y_max - y_min) < room_size**2,
                "obstacle",
                obstacle,
                "a wall that leaves part of the room free",
            )
            obstacle = (float(x_min), float(x_max), float(y_min), float(y_max))
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r} is not supported: use None or 'rgb_array'")

        self.room_size = float(room_size)
        self.target_center = center
        self.target_radius = float(target_radius)
        self.target_angular_step = float(target_angular_step)
        self.max_step = float(max_step)
        self.obstacle = obstacle
        self.render_mode = render_mode

        self.observation_space = spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.agent = np.zeros(2)
        self.target_angle = 0.0

    @property
    def target(self) -> np.ndarray:
        """The target's position."""
        angle = self.target_angle
        return self.target_center + self.target_radius * np.array([np.cos(angle), np.sin(angle)])

    def inside_obstacle(self, point: np.ndarray) -> bool:
        """Whether ``point`` lies strictly inside the obstacle (its boundary is free)."""
        if self.obstacle is None:
            return False
        x_min, x_max, y_min, y_max = self.obstacle
        return bool(x_min < point[0] < x_max and y_min < point[1] < y_max)

    def _observation(self) -> np.ndarray:
        half = self.room_size / 2
        return (np.concatenate([self.agent, self.target]) / half - 1.0).astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self.target_angle = float(self.np_random.uniform(0.0, 2 * np.pi))
        self.agent = self.np_random.uniform(0.0, self.room_size, size=2)
        while self.inside_obstacle(self.agent):
            self.agent = self.np_random.uniform(0.0, self.room_size, size=2)
        info = {"distance": float(np.linalg.norm(self.agent - self.target)), "blocked": False}
        return self._observation(), info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        action = check_action(action, self.action_space.shape)
        # The agent moves first (clipped at the walls; cancelled if it would end inside the obstacle) ...
        moved = np.clip(self.agent + self.max_step * action, 0.0, self.room_size)
        blocked = self.inside_obstacle(moved)
        if not blocked:
            self.agent = moved
        # ... then the target advances along its circle.
        self.target_angle = (self.target_angle + self.target_angular_step) % (2 * np.pi)
        distance = float(np.linalg.norm(self.agent - self.target))
        return self._observation(), -distance, False, False, {"distance": distance, "blocked": blocked}

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        size, margin = 400, 10
        scale = (size - 2 * margin) / self.room_size
        canvas = Canvas(size, size, background=(250, 250, 250))

        def px(point: np.ndarray) -> tuple[float, float]:
            # Room coordinates have y up; pixels have y down.
            return margin + point[0] * scale, size - margin - point[1] * scale

        canvas.rectangle(margin - 2, margin - 2, size - margin + 2, size - margin + 2, (60, 60, 60))
        canvas.rectangle(margin, margin, size - margin, size - margin, (250, 250, 250))
        cx, cy = px(self.target_center)
        canvas.ring(cx, cy, self.target_radius * scale, 1.5, (200, 200, 200))
        if self.obstacle is not None:
            x_min, x_max, y_min, y_max = self.obstacle
            canvas.rectangle(*px(np.array([x_min, y_min])), *px(np.array([x_max, y_max])), (90, 90, 90))
        canvas.disc(*px(self.target), 0.25 * scale, (220, 40, 40))
        canvas.disc(*px(self.agent), 0.25 * scale, (40, 80, 220))
        return canvas.frame


class ThesisTrackingObstacleEnv(ThesisTrackingEnv):
    """:class:`ThesisTrackingEnv` with the thesis's wall, the open rectangle 4 < x < 9, 5 < y < 6.

    The target's circle crosses the wall, so the agent must go around it and wait at its edge.
    Takes the same keywords as :class:`ThesisTrackingEnv`; ``obstacle`` defaults to the wall.
    """

    def __init__(self, obstacle: tuple[float, float, float, float] | None = THESIS_OBSTACLE, **kwargs: Any) -> None:
        super().__init__(obstacle=obstacle, **kwargs)
