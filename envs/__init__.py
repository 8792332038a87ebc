"""The thesis's three tasks as Gymnasium environments, and the reference controllers.

Importing this module (which ``import sb3_contcontrol`` does) registers
``ThesisTracking-v0``, ``ThesisTrackingObstacle-v0`` and ``ThesisCartPole-v0``.
"""

import gymnasium as gym

from .cart_pole import SurvivalReward, ThesisCartPoleEnv
from .reference import (
    DetourPursuitPolicy,
    GreedyPursuitPolicy,
    LinearCartPolePolicy,
    PlannedPursuitPolicy,
    RandomPolicy,
    cart_pole_lqr_gains,
)
from .tracking import THESIS_OBSTACLE, ThesisTrackingEnv, ThesisTrackingObstacleEnv
from .wrappers import ScaleReward

__all__ = [
    "THESIS_OBSTACLE",
    "DetourPursuitPolicy",
    "GreedyPursuitPolicy",
    "LinearCartPolePolicy",
    "PlannedPursuitPolicy",
    "RandomPolicy",
    "ScaleReward",
    "SurvivalReward",
    "ThesisCartPoleEnv",
    "ThesisTrackingEnv",
    "ThesisTrackingObstacleEnv",
    "cart_pole_lqr_gains",
]

_ENVIRONMENTS = {
    "ThesisTracking-v0": ("sb3_contcontrol.envs.tracking:ThesisTrackingEnv", 300),
    "ThesisTrackingObstacle-v0": ("sb3_contcontrol.envs.tracking:ThesisTrackingObstacleEnv", 300),
    "ThesisCartPole-v0": ("sb3_contcontrol.envs.cart_pole:ThesisCartPoleEnv", 1000),
}


def register_environments() -> None:
    """Register the three tasks with Gymnasium (once; later calls do nothing)."""
    for env_id, (entry_point, max_episode_steps) in _ENVIRONMENTS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry_point, max_episode_steps=max_episode_steps)


register_environments()
