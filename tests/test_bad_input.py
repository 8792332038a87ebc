"""Bad hyperparameters and unsupported spaces fail at construction, naming what is wrong."""

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from sb3_contcontrol import ADHDP, CAI, InterpolatingActors, WireFitting

ALGORITHMS = [WireFitting, ADHDP, InterpolatingActors, CAI]
ACTOR_CRITICS = [ADHDP, InterpolatingActors, CAI]


class UnboundedActions(gym.Env):
    observation_space = gym.spaces.Box(-1, 1, (2,), np.float32)
    action_space = gym.spaces.Box(-np.inf, np.inf, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return np.zeros(2, dtype=np.float32), {}

    def step(self, action):
        return np.zeros(2, dtype=np.float32), 0.0, False, False, {}


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_discrete_action_space_is_refused(algorithm):
    with pytest.raises(AssertionError, match="action spaces"):
        algorithm("MlpPolicy", "CartPole-v1")


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_unbounded_action_space_is_refused(algorithm):
    with pytest.raises(AssertionError, match="finite lower and upper bound"):
        algorithm("MlpPolicy", UnboundedActions())


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"gamma": 1.5}, "gamma"),
        ({"gamma": -0.1}, "gamma"),
        ({"exploration_std": -0.1}, "exploration_std"),
        ({"exploration": "boltzmann"}, "exploration"),
        ({"exploration_initial_eps": 1.5}, "exploration_initial_eps"),
        ({"exploration_final_eps": -0.1}, "exploration_final_eps"),
        ({"exploration_fraction": 0.0}, "exploration_fraction"),
        ({"learning_rate": -1.0}, "learning_rate"),
        ({"tau": 0.0}, "tau"),
        ({"tau": 2.0}, "tau"),
        ({"batch_size": 0}, "batch_size"),  # SB3 would train on empty minibatches
        ({"batch_size": 32.0}, "batch_size"),
        ({"buffer_size": 0}, "buffer_size"),  # SB3 would silently keep one transition
        ({"learning_starts": -1}, "learning_starts"),
        ({"policy_kwargs": {"use_target_networks": True}}, "use_target_networks"),
        ({"policy_kwargs": {"net_arch": {"pi": [8]}}}, "net_arch"),
        ({"policy_kwargs": {"net_arch": "64"}}, "net_arch"),  # torch would fail on it, naming nothing
        ({"policy_kwargs": {"net_arch": [64, 0]}}, "net_arch"),
        ({"train_freq": 0}, "train_freq"),  # SB3 fails on it only in learn(), with a bare assertion
        ({"gradient_steps": 1.5}, "gradient_steps"),  # SB3 would fail in train()
    ],
)
def test_out_of_range_hyperparameters(algorithm, kwargs, name):
    with pytest.raises(ValueError, match=name):
        algorithm("MlpPolicy", "ThesisCartPole-v0", **kwargs)


@pytest.mark.parametrize("algorithm", ACTOR_CRITICS)
@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"actor_update_probability": 1.5}, "actor_update_probability"),
        ({"actor_learning_rate": 0.0}, "actor_learning_rate"),
        ({"policy_kwargs": {"net_arch": {"pi": [64, -1], "vf": [64], "qf": [64]}}}, r"net_arch\['pi'\]"),
    ],
)
def test_out_of_range_actor_hyperparameters(algorithm, kwargs, name):
    with pytest.raises(ValueError, match=name):
        algorithm("MlpPolicy", "ThesisCartPole-v0", **kwargs)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_numpy_integers_and_tuples_are_taken_as_python_values(algorithm):
    """What the checks accept reaches SB3 in the form SB3 needs: it refuses a NumPy train_freq itself."""
    model = algorithm(
        "MlpPolicy",
        "ThesisCartPole-v0",
        train_freq=np.int64(2),
        gradient_steps=np.int64(3),
        policy_kwargs={"net_arch": (np.int64(16),)},
    )
    assert model.train_freq.frequency == 2 and type(model.train_freq.frequency) is int
    assert model.gradient_steps == 3 and type(model.gradient_steps) is int
    assert model.train_freq.unit.value == "step"


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"policy_kwargs": {"n_wires": 0}}, "n_wires"),
        ({"policy_kwargs": {"n_wires": 2.5}}, "n_wires"),
        ({"policy_kwargs": {"smoothing": -0.01}}, "smoothing"),
        ({"policy_kwargs": {"interpolation_eps": 0.0}}, "interpolation_eps"),
        ({"policy_kwargs": {"net_arch": {"pi": [8], "qf": [8]}}}, "net_arch"),
        ({"actor_update_probability": 0.5}, "actor_update_probability"),
        ({"actor_learning_rate": 0.01}, "actor_learning_rate"),
        ({"td_error_clip": 0.0}, "td_error_clip"),
        ({"td_error_clip": "1"}, "td_error_clip"),
        ({"td_error_clip": True}, "td_error_clip"),
    ],
)
def test_wire_fitting_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=name):
        WireFitting("MlpPolicy", "ThesisCartPole-v0", **kwargs)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"policy_kwargs": {"interpolation_points": 1}}, "interpolation_points"),
        ({"policy_kwargs": {"interpolation_points": 3.0}}, "interpolation_points"),
        ({"policy_kwargs": {"weight_function": "softplus"}}, "weight_function"),
        ({"policy_kwargs": {"actor_output_activation": th.nn.Tanh}}, "actor_output_activation"),
        ({"actor_rule": "eq3.8"}, "actor_rule"),
        ({"min_target": 0.0}, "min_target"),
    ],
)
def test_interpolating_actors_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=name):
        InterpolatingActors("MlpPolicy", "ThesisCartPole-v0", **kwargs)


def test_cai_variance_rate_out_of_range():
    with pytest.raises(ValueError, match="variance_rate"):
        CAI("MlpPolicy", "ThesisCartPole-v0", variance=True, variance_rate=0.0)


def test_cai_improve_toward_unknown():
    expected = r"improve_toward='clipped' is unknown: expected one of \('executed', 'sampled'\)"
    with pytest.raises(ValueError, match=expected):
        CAI("MlpPolicy", "ThesisCartPole-v0", improve_toward="clipped")


def test_thesis_mode_refuses_dropout():
    from stable_baselines3.common.torch_layers import FlattenExtractor

    class DropoutExtractor(FlattenExtractor):
        def __init__(self, observation_space):
            super().__init__(observation_space)
            self.flatten = th.nn.Sequential(th.nn.Flatten(), th.nn.Dropout(0.5))

    with pytest.raises(ValueError, match="dropout"):
        CAI(
            "MlpPolicy",
            "ThesisCartPole-v0",
            **CAI.presets["thesis"],
            policy_kwargs={"features_extractor_class": DropoutExtractor},
        )
