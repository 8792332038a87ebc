"""sb3-contcontrol: van Hasselt's continuous-action methods as Stable-Baselines3 algorithms.

Importing the package registers the thesis's environments with Gymnasium.
"""

from sb3_contcontrol import envs  # noqa: F401  (registers the environments)
from sb3_contcontrol.adhdp import ADHDP
from sb3_contcontrol.cai import CAI
from sb3_contcontrol.common.off_policy import DivergenceError
from sb3_contcontrol.common.schedules import DelayedActorUpdates, ExponentialSchedule
from sb3_contcontrol.interpolating_actors import InterpolatingActors
from sb3_contcontrol.wire_fitting import WireFitting

__version__ = "0.2.0.dev0"

__all__ = [
    "ADHDP",
    "CAI",
    "DelayedActorUpdates",
    "DivergenceError",
    "ExponentialSchedule",
    "InterpolatingActors",
    "WireFitting",
]
