"""Helpers for the tests of the learning rules: build a model and feed it one chosen transition."""

import copy

import numpy as np
import torch as th
from stable_baselines3.common.logger import configure


def online_model(algorithm, env_id="ThesisCartPole-v0", **kwargs):
    """A thesis-mode model with a silent logger, ready for ``train`` on a hand-made transition."""
    model = algorithm("MlpPolicy", env_id, **{**algorithm.presets["thesis"], "seed": 0, **kwargs})
    model.set_logger(configure(None, []))
    return model


def feed(model, obs, action, reward, next_obs, terminal=False):
    """Put one transition where thesis mode's ``train`` takes it from."""
    model._online_transition = (
        np.asarray(obs, dtype=np.float32).reshape(1, -1),
        np.asarray(action, dtype=np.float32).reshape(1, -1),
        np.asarray([reward], dtype=np.float32),
        np.asarray(next_obs, dtype=np.float32).reshape(1, -1),
        np.asarray([float(terminal)], dtype=np.float32),
    )


def parameters(module):
    return [p.detach().clone() for p in module.parameters()]


def snapshot(module):
    return copy.deepcopy(module)


def tensor(values):
    return th.as_tensor(np.asarray(values, dtype=np.float32)).reshape(1, -1)
