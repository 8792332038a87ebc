"""The two ways of running every method, as keyword dictionaries.

Each algorithm's ``presets`` class attribute completes these with its own learning rates:
``CAI("MlpPolicy", env, **CAI.presets["thesis"])``.

- ``THESIS_MODE``: the thesis's online learning. One plain-SGD update after every environment
  step from that step's transition alone; no replay buffer, no target network; learning from
  the first step.
- ``REPLAY_MODE``: SB3's usual off-policy machinery: a replay buffer, minibatches of 256, Adam,
  Polyak-averaged target networks (τ = 0.005), 100 random steps first, one-step targets.
"""

from typing import Any

THESIS_MODE: dict[str, Any] = {"online": True, "learning_starts": 0, "tau": None}

REPLAY_MODE: dict[str, Any] = {
    "online": False,
    "buffer_size": 1_000_000,
    "batch_size": 256,
    "learning_starts": 100,
    "tau": 0.005,
    "n_steps": 1,
}
