"""A learner whose values or parameters become NaN or infinite stops with an error that names the method,
the step and the quantity, before the environment is handed a NaN action."""

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from sb3_contcontrol import ADHDP, CAI, DivergenceError, InterpolatingActors, WireFitting

CLASSES = [ADHDP, CAI, InterpolatingActors, WireFitting]


class ActionRecorder(gym.Wrapper):
    """Keeps every action the environment is given."""

    def __init__(self, env):
        super().__init__(env)
        self.actions = []

    def step(self, action):
        self.actions.append(np.array(action, copy=True))
        return super().step(action)


def model_on_recorded_env(algorithm, mode):
    env = ActionRecorder(gym.make("ThesisTracking-v0"))
    model = algorithm("MlpPolicy", env, **{**algorithm.presets[mode], "seed": 0, "learning_starts": 0})
    return model, env


def poison(module):
    with th.no_grad():
        next(module.parameters()).fill_(float("nan"))


@pytest.mark.parametrize("mode", ["thesis", "replay"])
@pytest.mark.parametrize("algorithm", CLASSES, ids=lambda c: c.__name__)
def test_a_nan_policy_stops_learn_with_the_method_the_step_and_the_quantity(algorithm, mode):
    model, env = model_on_recorded_env(algorithm, mode)
    model.learn(50)
    poison(model.q_net if algorithm is WireFitting else model.actor)  # Wire Fitting's actions are its wires
    with pytest.raises(
        DivergenceError, match=rf"^{algorithm.__name__} diverged at step 50: the policy's action"
    ) as info:
        model.learn(50, reset_num_timesteps=False)
    assert "non-finite parameters: " in str(info.value) and "learning rates" in str(info.value)
    assert all(np.isfinite(action).all() for action in env.actions)  # the env never saw the NaN


@pytest.mark.parametrize("mode", ["thesis", "replay"])
def test_a_nan_critic_stops_cai_though_its_actor_would_stay_still(mode):
    """With δ NaN, δ > 0 is false: without the check CAI would go on acting on a sound actor with a broken
    critic, silently."""
    model, env = model_on_recorded_env(CAI, mode)
    model.learn(50)
    poison(model.critic)
    with pytest.raises(DivergenceError, match=r"^CAI diverged at step 5\d: the TD error δ is \[nan") as info:
        model.learn(50, reset_num_timesteps=False)
    assert "non-finite parameters: critic." in str(info.value)


def test_wire_fitting_with_too_large_a_rate_stops_with_the_error_not_inside_the_env():
    """A real divergence: Wire Fitting in thesis mode at rate 0.1 with rewards unscaled blows up within a few
    hundred steps (the as-ran protocol's grid point p7 on tracking)."""
    settings = {**WireFitting.presets["thesis"], "learning_rate": 0.1, "reward_scale": 1.0, "seed": 0}
    model = WireFitting("MlpPolicy", "ThesisTracking-v0", **settings)
    with pytest.raises(DivergenceError, match=r"^WireFitting diverged at step \d+: the policy's action"):
        model.learn(5000)


def test_all_finite_looks_at_every_value():
    from sb3_contcontrol.common.off_policy import all_finite

    assert all_finite(np.array([[0.5]], dtype=np.float32)) and all_finite(np.ones((2, 3)))
    assert not all_finite(np.array([[np.inf]])) and not all_finite(np.array([[np.nan]], dtype=np.float32))
    assert not all_finite(np.array([1.0, np.nan])) and not all_finite(np.array([[0.0, 0.0], [0.0, -np.inf]]))
