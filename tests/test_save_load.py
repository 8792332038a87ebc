"""Saving and loading gives the same parameters, predictions and internal state (ε, p, TD variance)."""

from operator import attrgetter

import numpy as np
import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env

from sb3_contcontrol import ADHDP, CAI, DelayedActorUpdates, InterpolatingActors, WireFitting

CASES = [
    (CAI, "thesis", {"variance": True, "exploration": "epsilon_greedy"}),
    (CAI, "replay", {"variance": True, "exploration": "gaussian"}),
    (ADHDP, "thesis", {"actor_update_probability": DelayedActorUpdates(), "exploration": "epsilon_greedy"}),
    (ADHDP, "replay", {"actor_update_probability": DelayedActorUpdates(), "exploration": "gaussian"}),
    (WireFitting, "thesis", {"exploration": "epsilon_greedy", "policy_kwargs": {"n_wires": 5, "share_network": False}}),
    (WireFitting, "replay", {"exploration": "gaussian", "policy_kwargs": {"n_wires": 5, "smoothing": 0.1}}),
    (
        InterpolatingActors,
        "thesis",
        {
            "actor_update_probability": DelayedActorUpdates(),
            "exploration": "epsilon_greedy",
            "policy_kwargs": {"interpolation_points": 4, "weight_function": "square"},
        },
    ),
    (InterpolatingActors, "replay", {"actor_rule": "gradient", "exploration": "gaussian"}),
]


@pytest.mark.parametrize("algorithm, mode, kwargs", CASES)
def test_save_load_is_exact(tmp_path, algorithm, mode, kwargs):
    settings = {**algorithm.presets[mode], **kwargs, "seed": 0}
    settings["policy_kwargs"] = {"net_arch": [16], **kwargs.get("policy_kwargs", {})}
    if mode == "replay":
        settings.update(buffer_size=500, batch_size=16, learning_starts=20)
    model = algorithm("MlpPolicy", "ThesisTracking-v0", **settings).learn(300)
    path = tmp_path / "model.zip"
    model.save(path)
    loaded = algorithm.load(path, env=make_vec_env("ThesisTracking-v0", n_envs=1, seed=1))

    for name, tensor in model.policy.state_dict().items():
        assert th.equal(tensor, loaded.policy.state_dict()[name]), name
    (_, *optimizers), _ = model._get_torch_save_params()
    for name in optimizers:
        original = attrgetter(name)(model).state_dict()["state"]
        restored = attrgetter(name)(loaded).state_dict()["state"]
        assert original.keys() == restored.keys(), name
        for key in original:
            for field, value in original[key].items():
                assert th.equal(th.as_tensor(value), th.as_tensor(restored[key][field])), (name, key, field)
    assert loaded.policy_kwargs == model.policy_kwargs
    observations = np.random.default_rng(0).uniform(-1, 1, size=(20, 4)).astype(np.float32)
    np.testing.assert_array_equal(
        model.predict(observations, deterministic=True)[0], loaded.predict(observations, deterministic=True)[0]
    )
    assert loaded.exploration_rate == model.exploration_rate
    assert loaded.actor_update_schedule(0.3) == model.actor_update_schedule(0.3)
    assert loaded.exploration_schedule(0.3) == model.exploration_schedule(0.3)
    assert loaded._current_progress_remaining == model._current_progress_remaining
    if algorithm is CAI:
        assert loaded.td_error_variance == model.td_error_variance != 1.0
    if algorithm is InterpolatingActors:
        assert loaded.actor_rule == model.actor_rule
    # The loaded model keeps learning, and the aliases point at the loaded networks.
    if algorithm is WireFitting:
        assert loaded.q_net is loaded.policy.q_net
    else:
        assert loaded.actor is loaded.policy.actor and loaded.critic is loaded.policy.critic
    loaded.learn(50, reset_num_timesteps=False)


@pytest.mark.parametrize("algorithm", [ADHDP, CAI])
def test_a_plain_n_step_model_loads_with_its_n_step_buffer_and_no_warning(tmp_path, algorithm):
    import warnings

    from stable_baselines3.common.buffers import NStepReplayBuffer

    model = algorithm("MlpPolicy", "ThesisTracking-v0", buffer_size=100, seed=0)  # replay mode: 3-step returns
    model.save(tmp_path / "model.zip")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # SB3 warns that n_steps is ignored when the saved buffer class is given
        loaded = algorithm.load(tmp_path / "model.zip")
    assert isinstance(loaded.replay_buffer, NStepReplayBuffer)
    assert loaded.n_steps == loaded.replay_buffer.n_steps == 3 and loaded.replay_buffer.gamma == loaded.gamma


@pytest.mark.parametrize("index", range(len(CASES)))
def test_a_model_saved_by_an_earlier_version_loads_and_acts_the_same(index):
    """tests/saved-models/: zips saved by the version named in actions.json (tests/saved_models.py)."""
    import json

    from tests import saved_models

    algorithm, mode, _ = CASES[index]
    record = json.loads((saved_models.FOLDER / "actions.json").read_text())
    name = saved_models.case_name(algorithm, mode, index)
    loaded = algorithm.load(saved_models.FOLDER / f"{name}.zip")
    actions = loaded.predict(np.asarray(record["observations"], dtype=np.float32), deterministic=True)[0]
    expected = record["models"][name]
    np.testing.assert_allclose(actions, expected["actions"], rtol=1e-5, atol=1e-6)
    assert saved_models.state(loaded) == pytest.approx({key: expected[key] for key in saved_models.state(loaded)})
    loaded.set_env(make_vec_env("ThesisTracking-v0", n_envs=1, seed=1))
    loaded.learn(20, reset_num_timesteps=False)  # and goes on learning
