"""Input checks shared by the environments: clear errors at the point of entry."""

from typing import Any

import numpy as np


def require(condition: bool, name: str, value: Any, accepted: str) -> None:
    """Raise a ValueError naming the parameter, the value given and what is accepted."""
    if not condition:
        raise ValueError(f"{name}={value!r} is out of range: expected {accepted}")


def check_action(action: Any, shape: tuple[int, ...]) -> np.ndarray:
    """Return ``action`` as a float64 array clipped to [-1, 1], or raise for a wrong shape or NaN/inf.

    A scalar is accepted for a one-dimensional action space.
    """
    array = np.asarray(action, dtype=np.float64)
    if array.shape != shape and not (array.size == 1 and shape == (1,)):
        raise ValueError(f"action has shape {array.shape}, expected {shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"action contains NaN or inf: {array}")
    return np.clip(array.reshape(shape), -1.0, 1.0)
