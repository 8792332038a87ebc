"""Reference controllers whose scores are reported beside the learned ones.

Each has SB3's ``predict(observation, state, episode_start, deterministic)`` signature, so
``stable_baselines3.common.evaluation.evaluate_policy`` accepts it as it accepts a model.
Observations may be single or batched (as a VecEnv gives them).
"""

from typing import Any

import gymnasium as gym
import numpy as np

from .cart_pole import ThesisCartPoleEnv
from .tracking import ThesisTrackingEnv


class _Controller:
    """Shared ``predict`` plumbing: batch the observation, call ``_act``, unbatch."""

    def _act(self, observations: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def predict(
        self,
        observation: np.ndarray,
        state: tuple[np.ndarray, ...] | None = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, None]:
        observation = np.asarray(observation, dtype=np.float64)
        single = observation.ndim == 1
        actions = self._act(observation.reshape(1, -1) if single else observation).astype(np.float32)
        return (actions[0] if single else actions), None


def _unwrap(env: gym.Env | Any, expected: type) -> Any:
    base = env.unwrapped if isinstance(env, gym.Env) else env
    if not isinstance(base, expected):
        raise TypeError(f"env must be a {expected.__name__} (or a wrapper of one), got {type(base).__name__}")
    return base


class RandomPolicy(_Controller):
    """Uniformly random actions from ``action_space``.

    :param action_space: the Box to sample from
    :param seed: seed of the policy's own generator
    """

    def __init__(self, action_space: gym.spaces.Box, seed: int | None = None) -> None:
        self.action_space = action_space
        self.rng = np.random.default_rng(seed)

    def _act(self, observations: np.ndarray) -> np.ndarray:
        low, high = self.action_space.low, self.action_space.high
        return self.rng.uniform(low, high, size=(len(observations), *self.action_space.shape))


class GreedyPursuitPolicy(_Controller):
    """Move straight toward the target's next position at full speed, ignoring any wall.

    The move is the vector to where the target will be after this step, scaled so that its
    larger component is at most ``max_step`` (an exact landing when the target is that close).

    :param env: a tracking environment (or a wrapper of one); its constants are read from it
    """

    def __init__(self, env: gym.Env) -> None:
        base = _unwrap(env, ThesisTrackingEnv)
        self.half_room = base.room_size / 2
        self.center = base.target_center.copy()
        self.angular_step = base.target_angular_step
        self.max_step = base.max_step

    def _positions(self, observations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The agents' positions and their targets' next positions, in room units."""
        positions = (observations + 1.0) * self.half_room
        cos, sin = np.cos(self.angular_step), np.sin(self.angular_step)
        rotation = np.array([[cos, -sin], [sin, cos]])
        return positions[:, :2], self.center + (positions[:, 2:] - self.center) @ rotation.T

    def _action(self, move: np.ndarray) -> np.ndarray:
        """The action for each desired ``move``: the move itself, shrunk to the largest step allowed."""
        largest = np.max(np.abs(move), axis=1, keepdims=True)
        shrink = np.maximum(largest / self.max_step, 1.0)
        return move / shrink / self.max_step

    def _act(self, observations: np.ndarray) -> np.ndarray:
        agent, next_target = self._positions(observations)
        return self._action(next_target - agent)


def crosses(start: np.ndarray, end: np.ndarray, box: tuple[float, float, float, float]) -> bool:
    """Whether the segment from ``start`` to ``end`` passes through the open rectangle ``box``
    (Liang-Barsky clipping; touching the boundary does not count)."""
    x_min, x_max, y_min, y_max = box
    low, high = 0.0, 1.0
    delta = end - start
    for d, p, lo, hi in ((delta[0], start[0], x_min, x_max), (delta[1], start[1], y_min, y_max)):
        if abs(d) < 1e-12:
            if not lo < p < hi:
                return False
            continue
        t0, t1 = sorted(((lo - p) / d, (hi - p) / d))
        low, high = max(low, t0), min(high, t1)
    return high - low > 1e-9


class DetourPursuitPolicy(GreedyPursuitPolicy):
    """Greedy pursuit that knows the wall: toward the target's next position along the shortest
    path round the obstacle (through points just outside its corners); when the target is inside
    the wall, toward the nearest point of the wall's edge. Not one of the spec's references: an
    estimate of what a policy that learned the detour can score, here to put the targets in scale.

    :param env: a tracking environment (or a wrapper of one); on one without an obstacle it is
        greedy pursuit
    :param margin: how far outside the wall's corners the path turns
    """

    def __init__(self, env: gym.Env, margin: float = 0.01) -> None:
        super().__init__(env)
        self.obstacle = _unwrap(env, ThesisTrackingEnv).obstacle
        if self.obstacle is not None:
            x_min, x_max, y_min, y_max = self.obstacle
            self.corners = [
                np.array([x, y]) for x in (x_min - margin, x_max + margin) for y in (y_min - margin, y_max + margin)
            ]
            self.margin = margin

    def _waypoint(self, agent: np.ndarray, goal: np.ndarray) -> np.ndarray:
        """The first point of the shortest path from ``agent`` to ``goal`` round the obstacle."""
        box = self.obstacle
        x_min, x_max, y_min, y_max = box
        if x_min < goal[0] < x_max and y_min < goal[1] < y_max:  # the target is in the wall
            edges = [
                np.array([x_min - self.margin, goal[1]]),
                np.array([x_max + self.margin, goal[1]]),
                np.array([goal[0], y_min - self.margin]),
                np.array([goal[0], y_max + self.margin]),
            ]
            goal = min(edges, key=lambda point: np.linalg.norm(point - goal))
        nodes = [agent, *self.corners, goal]
        # Dijkstra over the visibility graph of the agent, the four corners and the goal.
        cost = [0.0] + [np.inf] * (len(nodes) - 1)
        first = [None] * len(nodes)
        todo = set(range(len(nodes)))
        while todo:
            here = min(todo, key=lambda i: cost[i])
            todo.remove(here)
            if here == len(nodes) - 1 or cost[here] == np.inf:
                break
            for there in todo:
                if crosses(nodes[here], nodes[there], box):
                    continue
                through = cost[here] + float(np.linalg.norm(nodes[there] - nodes[here]))
                if through < cost[there]:
                    cost[there] = through
                    first[there] = there if here == 0 else first[here]
        step = first[-1]
        return goal if step is None else nodes[step]

    def _act(self, observations: np.ndarray) -> np.ndarray:
        if self.obstacle is None:
            return super()._act(observations)
        agents, next_targets = self._positions(observations)
        moves = [self._waypoint(agent, goal) - agent for agent, goal in zip(agents, next_targets, strict=True)]
        return self._action(np.array(moves))


class PlannedPursuitPolicy(DetourPursuitPolicy):
    """The best tracking controller this project has: detour pursuit's waypoints (the target's next
    position, or round the wall the first corner of the shortest path) reached with per-axis moves.

    The agent may move up to ``max_step`` along each axis at once, so the move that brings it
    closest to a point is that point's offset clipped to ``[-max_step, max_step]`` per axis, which
    is longer than greedy pursuit's move along the straight line whenever the line is not diagonal.
    A per-axis move that would end inside the wall (the env would cancel it) falls back to the
    straight move toward the waypoint, which the visibility graph keeps out of the wall. On the
    plain task this is the one-step optimal move; the benchmarks use it as the tasks' upper
    reference (normalised score 1).

    :param env: a tracking environment (or a wrapper of one), with or without the wall
    :param margin: how far outside the wall's corners the path turns
    """

    def _act(self, observations: np.ndarray) -> np.ndarray:
        agents, next_targets = self._positions(observations)
        if self.obstacle is None:
            waypoints = next_targets
        else:
            waypoints = np.array([self._waypoint(a, g) for a, g in zip(agents, next_targets, strict=True)])
        offsets = waypoints - agents
        moves = np.clip(offsets, -self.max_step, self.max_step)
        if self.obstacle is not None:
            x_min, x_max, y_min, y_max = self.obstacle
            ends = agents + moves
            inside = (x_min < ends[:, 0]) & (ends[:, 0] < x_max) & (y_min < ends[:, 1]) & (ends[:, 1] < y_max)
            if inside.any():
                moves[inside] = self._action(offsets[inside]) * self.max_step
        return moves / self.max_step


def cart_pole_lqr_gains(
    env: ThesisCartPoleEnv,
    state_cost: tuple[float, float, float, float] = (1.0, 1.0, 10.0, 1.0),
    force_cost: float = 0.01,
) -> np.ndarray:
    """Discrete-time LQR gains K (force = -K · state) for the cart pole linearised upright.

    Linearising the Barto-Sutton-Anderson equations at θ = θ̇ = 0 and taking one Euler step of
    ``env.tau`` gives s' = A s + B F; the Riccati recursion is iterated to its fixed point.

    :param env: the cart pole whose constants to use
    :param state_cost: diagonal of the state cost Q for (x, ẋ, θ, θ̇)
    :param force_cost: the force cost R
    """
    total_mass = env.cart_mass + env.pole_mass
    length = env.pole_half_length
    denominator = length * (4.0 / 3.0 - env.pole_mass / total_mass)
    # θ̈ = (g θ - F / M) / denominator;  ẍ = F / M - m_p l θ̈ / M
    theta_acc_theta, theta_acc_force = env.gravity / denominator, -1.0 / (total_mass * denominator)
    coupling = env.pole_mass * length / total_mass
    x_acc_theta, x_acc_force = -coupling * theta_acc_theta, 1.0 / total_mass - coupling * theta_acc_force
    continuous = np.array([[0, 1, 0, 0], [0, 0, x_acc_theta, 0], [0, 0, 0, 1], [0, 0, theta_acc_theta, 0]], dtype=float)
    a = np.eye(4) + env.tau * continuous
    b = env.tau * np.array([[0.0], [x_acc_force], [0.0], [theta_acc_force]])
    q, r = np.diag(state_cost), np.array([[force_cost]])
    p = q.copy()
    for _ in range(10_000):
        gain = np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)
        p_next = q + a.T @ p @ (a - b @ gain)
        if np.max(np.abs(p_next - p)) < 1e-10:
            p = p_next
            break
        p = p_next
    return np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)[0]


class LinearCartPolePolicy(_Controller):
    """A linear state-feedback controller for the cart pole: F = -K · (x, ẋ, θ, θ̇), clipped.

    :param env: the cart pole (or a wrapper of one); its constants and observation scale are read from it
    :param gains: K in newtons per unit of physical state; by default the LQR gains of
        :func:`cart_pole_lqr_gains` for this env's constants
    """

    def __init__(self, env: gym.Env, gains: np.ndarray | None = None) -> None:
        base = _unwrap(env, ThesisCartPoleEnv)
        self.gains = cart_pole_lqr_gains(base) if gains is None else np.asarray(gains, dtype=np.float64)
        if self.gains.shape != (4,):
            raise ValueError(f"gains has shape {self.gains.shape}, expected (4,)")
        self.observation_scale = base.observation_scale
        self.force_mag = base.force_mag

    def _act(self, observations: np.ndarray) -> np.ndarray:
        state = observations * self.observation_scale
        force = -state @ self.gains
        return np.clip(force / self.force_mag, -1.0, 1.0)[:, None]
