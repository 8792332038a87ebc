"""SB3-style checks run over all four algorithms, both modes and both explorations (as sb3-contrib's tests)."""

import numpy as np
import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.noise import NormalActionNoise
from stable_baselines3.common.vec_env import VecNormalize

from sb3_contcontrol import ADHDP, CAI, DelayedActorUpdates, InterpolatingActors, WireFitting

ALGORITHMS = [WireFitting, ADHDP, InterpolatingActors, CAI]
MODES = ["thesis", "replay"]
EXPLORATIONS = ["gaussian", "epsilon_greedy"]
SMALL = {"policy_kwargs": {"net_arch": [16]}}


def make(algorithm, mode, exploration, env="ThesisTracking-v0", **kwargs):
    settings = {**algorithm.presets[mode], "exploration": exploration, "seed": 0, **SMALL}
    if mode == "replay":
        settings.update(buffer_size=1_000, batch_size=32, learning_starts=50)
    settings.update(kwargs)
    return algorithm("MlpPolicy", env, **settings)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("exploration", EXPLORATIONS)
def test_short_learn(algorithm, mode, exploration):
    model = make(algorithm, mode, exploration).learn(300)
    assert model.num_timesteps == 300
    assert model._n_updates > 0
    action, _ = model.predict(np.zeros(4, dtype=np.float32), deterministic=True)
    assert action.shape == (2,) and np.all(np.abs(action) <= 1)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("mode", MODES)
def test_same_seed_same_run(algorithm, mode):
    # Wire Fitting has no separate actor; the others run their delayed versions, which draw random numbers.
    delayed = {} if algorithm is WireFitting else {"actor_update_probability": DelayedActorUpdates()}

    def run():
        model = make(algorithm, mode, "epsilon_greedy", **delayed).learn(400)
        return th.cat([p.flatten() for p in model.policy.parameters()])

    first, second = run(), run()
    assert th.equal(first, second)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_different_seeds_differ(algorithm):
    first = make(algorithm, "thesis", "gaussian", seed=1).learn(200)
    second = make(algorithm, "thesis", "gaussian", seed=2).learn(200)
    assert not th.equal(next(first.policy.parameters()), next(second.policy.parameters()))


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("mode", MODES)
def test_several_envs(algorithm, mode):
    env = make_vec_env("ThesisTracking-v0", n_envs=3, seed=0)
    model = make(algorithm, mode, "gaussian", env=env).learn(300)
    assert model.num_timesteps >= 300
    assert model._n_updates > 0


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("mode", MODES)
def test_vec_normalize(algorithm, mode):
    env = VecNormalize(make_vec_env("ThesisCartPole-v0", n_envs=2, seed=0), gamma=0.99)
    model = make(algorithm, mode, "gaussian", env=env).learn(300)
    assert model._n_updates > 0
    assert env.obs_rms.count > 300


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_user_action_noise_is_applied(algorithm):
    noise = NormalActionNoise(mean=np.zeros(2), sigma=0.5 * np.ones(2))
    model = make(algorithm, "thesis", None, action_noise=noise)
    model.learn(1)
    model._last_obs = np.zeros((1, 4), dtype=np.float32)
    greedy, _ = model.predict(model._last_obs, deterministic=True)
    executed, buffered = model._sample_action(learning_starts=0, action_noise=noise, n_envs=1)
    assert not np.allclose(executed, greedy)
    assert np.all(np.abs(buffered) <= 1)


def test_no_exploration_executes_the_greedy_action():
    model = make(CAI, "thesis", None)
    model.learn(1)
    model._last_obs = np.full((1, 4), 0.3, dtype=np.float32)
    greedy, _ = model.predict(model._last_obs, deterministic=True)
    executed, _ = model._sample_action(learning_starts=0, n_envs=1)
    np.testing.assert_allclose(executed, greedy, rtol=1e-6)


def test_epsilon_greedy_takes_random_actions_at_rate_epsilon():
    model = make(CAI, "thesis", "epsilon_greedy")
    model.learn(1)
    model._last_obs = np.zeros((1, 4), dtype=np.float32)
    greedy, _ = model.predict(model._last_obs, deterministic=True)
    for epsilon in (0.0, 0.3):
        model.exploration_rate = epsilon
        actions = np.array([model._sample_action(0, None, 1)[1][0] for _ in range(2000)])
        random_fraction = np.mean(np.any(np.abs(actions - greedy) > 1e-6, axis=1))
        assert random_fraction == pytest.approx(epsilon, abs=0.04)


def test_gaussian_exploration_has_the_configured_std():
    model = make(CAI, "thesis", "gaussian", exploration_std=0.1)
    model.learn(1)
    model._last_obs = np.zeros((1, 4), dtype=np.float32)
    greedy, _ = model.predict(model._last_obs, deterministic=True)
    actions = np.array([model._sample_action(0, None, 1)[1][0] for _ in range(4000)])
    inside = np.all(np.abs(greedy) < 0.6)  # far from the clipping bounds
    assert inside
    np.testing.assert_allclose(actions.mean(axis=0), greedy[0], atol=0.01)
    np.testing.assert_allclose(actions.std(axis=0), 0.1, rtol=0.06)


def test_learn_without_arguments_uses_the_documented_default(monkeypatch):
    assert CAI.default_total_timesteps == 100_000
    monkeypatch.setattr(CAI, "default_total_timesteps", 64)
    model = make(CAI, "thesis", "gaussian").learn()
    assert model.num_timesteps == 64


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_plain_constructor_is_replay_mode(algorithm):
    model = algorithm("MlpPolicy", "ThesisCartPole-v0")
    assert not model.online
    assert any(name.endswith("_target") for name, _ in model.policy.named_children())
    optimizers = [module.optimizer for module in model.policy.children() if hasattr(module, "optimizer")]
    assert optimizers and all(isinstance(optimizer, th.optim.Adam) for optimizer in optimizers)


@pytest.mark.parametrize("algorithm", [ADHDP, CAI, WireFitting])
def test_plain_constructor_takes_three_step_returns_and_a_decaying_rate_the_presets_neither(algorithm):
    from stable_baselines3.common.buffers import NStepReplayBuffer

    plain = algorithm("MlpPolicy", "ThesisCartPole-v0")
    assert plain.n_steps == 3 and isinstance(plain.replay_buffer, NStepReplayBuffer)
    assert plain.replay_buffer.n_steps == 3 and plain.replay_buffer.gamma == plain.gamma
    assert [plain.lr_schedule(p) for p in (1.0, 0.25)] == pytest.approx([1e-3, 2.5e-4])
    assert plain.actor_lr_schedule(0.25) == pytest.approx(2.5e-4)
    online = algorithm("MlpPolicy", "ThesisCartPole-v0", online=True)  # thesis mode: one-step, no error
    assert online.n_steps == 1
    for mode in ("thesis", "replay"):
        preset = algorithm("MlpPolicy", "ThesisCartPole-v0", **algorithm.presets[mode])
        assert preset.n_steps == 1 and not isinstance(preset.replay_buffer, NStepReplayBuffer), mode
        assert preset.lr_schedule(0.25) == preset.lr_schedule(1.0), mode
    assert algorithm("MlpPolicy", "ThesisCartPole-v0", n_steps=1).n_steps == 1
    # Interpolating Actors inherits ADHDP's constructor but not this default: its plain one is one-step.
    assert InterpolatingActors("MlpPolicy", "ThesisCartPole-v0").n_steps == 1


def test_the_package_reports_the_version_it_was_installed_as():
    from importlib.metadata import version

    import sb3_contcontrol

    assert sb3_contcontrol.__version__ == version("sb3-contcontrol")
