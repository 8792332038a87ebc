"""The closed-form backward pass of thesis mode equals autograd's, bit for bit."""

import pytest
import torch as th
from stable_baselines3.common.torch_layers import create_mlp
from torch import nn

from sb3_contcontrol.common.closed_form import ClosedFormMLP, closed_form
from sb3_contcontrol.common.policies import MLP


@pytest.mark.parametrize("activation", [nn.Tanh, nn.ReLU])
@pytest.mark.parametrize("hidden", [[64], [32, 16], []])
@pytest.mark.parametrize("batch", [1, 2, 5])
@pytest.mark.parametrize("outputs", [1, 3])
def test_gradients_equal_autograds_bit_for_bit(activation, hidden, batch, outputs):
    th.manual_seed(batch + 10 * outputs + len(hidden))
    net = MLP(*create_mlp(6, outputs, hidden, activation))
    x = th.randn(batch, 6, requires_grad=True)
    grad_out = th.randn(batch, outputs)
    expected = th.autograd.grad(net(x), [*net.parameters(), x], grad_outputs=grad_out)

    form = ClosedFormMLP(net)
    y, cache = form.forward(x.detach())
    assert th.equal(y, net(x).detach())
    grads, input_grad = form.backward(cache, grad_out, input_grad=True)
    assert len(grads) == len(list(net.parameters()))
    for got, want in zip([*grads, input_grad], expected, strict=True):
        assert got.shape == want.shape and th.equal(got, want)


def test_the_closed_form_follows_in_place_updates_of_the_parameters():
    net = MLP(*create_mlp(3, 1, [8], nn.Tanh))
    form = ClosedFormMLP(net)
    x = th.randn(2, 3)
    with th.no_grad():
        net[0].weight.add_(1.0)
    assert th.equal(form.forward(x)[0], net(x).detach())


def test_what_has_no_closed_form_keeps_autograd():
    with pytest.raises(TypeError, match="Sigmoid"):
        ClosedFormMLP(nn.Sequential(nn.Linear(3, 4), nn.Sigmoid(), nn.Linear(4, 1)))
    with pytest.raises(TypeError, match="bias"):
        ClosedFormMLP(nn.Sequential(nn.Linear(3, 4, bias=False)))
    from sb3_contcontrol import CAI

    model = CAI("MlpPolicy", "ThesisTracking-v0", online=True, policy_kwargs={"net_arch": [8]})
    assert closed_form(model.critic, model.critic.value_net) is not None
    model.critic.register_forward_hook(lambda *args: None)  # a hook would not run: autograd it is
    assert closed_form(model.critic, model.critic.value_net) is None


@pytest.mark.parametrize("name", ["exp", "square"])
def test_interpolation_and_weight_backward_equal_autograds(name):
    from sb3_contcontrol.interpolating_actors.interpolating_actors import (
        interpolation_backward,
        weight_function_backward,
    )
    from sb3_contcontrol.interpolating_actors.policies import weight_function

    th.manual_seed(3)
    y = th.randn(4, 2, 5, requires_grad=True)
    values = th.linspace(-1.0, 1.0, 5)
    f_y = weight_function(y, name)
    grad = th.randn(4, 2)
    (expected,) = th.autograd.grad((f_y * values).sum(dim=2) / f_y.sum(dim=2), y, grad_outputs=grad)
    with th.no_grad():
        dq_df = interpolation_backward(f_y, values, grad)
        got = weight_function_backward(y, f_y, dq_df, name)
    assert th.equal(got, expected)


LINEAR = {"net_arch": [16], "actor_output": "linear"}


def test_both_paths_of_a_thesis_mode_update_learn_the_same_numbers():
    """Every method's closed-form update against its autograd path (forms switched off), same seed."""
    from sb3_contcontrol import ADHDP, CAI, InterpolatingActors

    cases = [
        (CAI, {"variance": True}),
        # A linear actor with a large β steps outside [-1, 1], where the three actor gradients differ.
        (ADHDP, {"actor_gradient": "clipped", "actor_learning_rate": 0.5, "policy_kwargs": LINEAR}),
        (ADHDP, {"actor_gradient": "straight_through", "actor_learning_rate": 0.5, "policy_kwargs": LINEAR}),
        (
            InterpolatingActors,
            {"actor_rule": "normalized", "policy_kwargs": {"net_arch": [16, 8], "weight_function": "square"}},
        ),
        (InterpolatingActors, {"actor_rule": "gradient"}),
    ]
    for algorithm, kwargs in cases:
        trained = []
        for closed in (True, False):
            settings = {**algorithm.presets["thesis"], "policy_kwargs": {"net_arch": [16]}, **kwargs}
            model = algorithm("MlpPolicy", "ThesisTracking-v0", seed=5, **settings)
            assert model._actor_form.mlp is not None and model._critic_form.mlp is not None
            if not closed:
                model._actor_form.mlp = model._critic_form.mlp = None
            trained.append(list(model.learn(300).policy.parameters()))
        for a, b in zip(*trained, strict=True):
            assert th.equal(a, b), (algorithm.__name__, kwargs)


def test_both_paths_of_a_replay_mode_update_learn_and_log_the_same_numbers():
    """Replay mode's closed-form gradients (stored for Adam) against autograd's loss.backward(), same seed:
    the parameters after learning and the losses the next updates log."""
    from sb3_contcontrol import ADHDP, CAI, InterpolatingActors

    cases = [
        (CAI, {}),
        (CAI, {"variance": True, "policy_kwargs": {"net_arch": [16, 8], "activation_fn": th.nn.ReLU}}),
        (ADHDP, {"policy_kwargs": {"net_arch": [16, 8], "activation_fn": th.nn.ReLU}}),
        (ADHDP, {"actor_gradient": "clipped", "actor_learning_rate": 0.5, "policy_kwargs": LINEAR}),
        (ADHDP, {"actor_gradient": "straight_through", "actor_learning_rate": 0.5, "policy_kwargs": LINEAR}),
        (
            InterpolatingActors,
            {"actor_rule": "normalized", "policy_kwargs": {"net_arch": [16], "weight_function": "square"}},
        ),
        (InterpolatingActors, {"actor_rule": "gradient"}),
    ]
    for algorithm, kwargs in cases:
        trained, logged = [], []
        for closed in (True, False):
            settings = {**algorithm.presets["replay"], "policy_kwargs": {"net_arch": [16]}, "learning_starts": 50}
            settings.update(batch_size=24, **kwargs)
            model = algorithm("MlpPolicy", "ThesisTracking-v0", seed=5, **settings)
            assert model._actor_form.mlp is not None and model._critic_form.mlp is not None
            if not closed:
                model._replay_closed_form = False
            model.learn(150)
            model.train(gradient_steps=3, batch_size=24)
            trained.append(list(model.policy.parameters()))
            logged.append({key: model.logger.name_to_value[key] for key in ("train/critic_loss", "train/actor_loss")})
        for a, b in zip(*trained, strict=True):
            assert th.equal(a, b), (algorithm.__name__, kwargs)
        assert logged[0] == logged[1], (algorithm.__name__, kwargs)


@pytest.mark.parametrize("relative", [False, True])
@pytest.mark.parametrize("smoothing", [0.0, 0.3])
@pytest.mark.parametrize("batch, wires, action_dim", [(1, 9, 1), (2, 4, 2), (3, 1, 3)])
def test_wire_interpolation_backward_equals_autograds(relative, smoothing, batch, wires, action_dim):
    from sb3_contcontrol.wire_fitting.policies import (
        wire_interpolation,
        wire_interpolation_and_backward,
        wire_interpolation_backward,
    )

    th.manual_seed(batch * wires)
    wire_actions = th.tanh(th.randn(batch, wires, action_dim)).requires_grad_(True)
    wire_values = th.randn(batch, wires).requires_grad_(True)
    actions, grad = th.rand(batch, action_dim) * 2 - 1, th.randn(batch, 1)
    q_value = wire_interpolation(wire_actions, wire_values, actions, smoothing, 1e-6, relative)
    expected = th.autograd.grad(q_value, (wire_actions, wire_values), grad_outputs=grad)
    with th.no_grad():
        got = wire_interpolation_backward(wire_actions, wire_values, actions, smoothing, 1e-6, relative, grad)
        interpolation = (wire_actions, wire_values, actions, smoothing, 1e-6, relative)
        closed_q_value, _ = wire_interpolation_and_backward(*interpolation)
    for a, b in zip(got, expected, strict=True):
        assert th.equal(a, b)
    # The closed form's Q, one value per state, is the interpolation's, bit for bit.
    assert closed_q_value.shape == (batch, 1) and th.equal(closed_q_value, q_value.detach())


@pytest.mark.parametrize("share_network, advantage_scaling", [(True, 1.0), (False, 1.0), (True, 0.5)])
def test_wire_fittings_closed_form_and_autograd_updates_learn_the_same_numbers(share_network, advantage_scaling):
    from sb3_contcontrol import WireFitting

    trained = []
    for closed in (True, False):
        policy_kwargs = {"net_arch": [16], "share_network": share_network, "relative_smoothing": True}
        settings = {**WireFitting.presets["thesis"], "learning_rate": 1e-3, "policy_kwargs": policy_kwargs}
        settings["advantage_scaling"] = advantage_scaling
        model = WireFitting("MlpPolicy", "ThesisTracking-v0", seed=2, **settings)
        assert model._wire_forms is not None
        if not closed:
            model._wire_forms = None
        trained.append(list(model.learn(300).policy.parameters()))
    for a, b in zip(*trained, strict=True):
        assert th.equal(a, b)


def test_thesis_mode_runs_sb3s_own_loop_and_updates_after_every_step():
    """Thesis mode has no collection loop of its own: SB3's collect_rollouts collects one step a call, then
    learn() updates once, from the step after learning_starts on, and a callback that returns False stops it."""
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm

    from sb3_contcontrol import ADHDP, CAI, InterpolatingActors, WireFitting

    for cls in (CAI, ADHDP, InterpolatingActors, WireFitting):
        assert cls.collect_rollouts is OffPolicyAlgorithm.collect_rollouts

    class Record(BaseCallback):
        def __init__(self):
            super().__init__()
            self.updates = []

        def _on_step(self):
            self.updates.append((self.num_timesteps, self.model._n_updates))
            return self.num_timesteps < 260  # stops the run, as a callback may

    env = make_vec_env("ThesisCartPole-v0", n_envs=2, seed=1, env_kwargs={"reward_mode": "survival"})
    model = CAI("MlpPolicy", env, seed=1, **{**CAI.presets["thesis"], "learning_starts": 7})
    record = Record()
    model.learn(200, callback=record)
    model.learn(200, callback=record, reset_num_timesteps=False)
    # the updates made before step N: one after each earlier step past learning_starts (2 envs a step)
    expected = [(n, sum(1 for earlier in range(2, n, 2) if earlier > 7)) for n in range(2, 261, 2)]
    assert record.updates == expected and model.num_timesteps == 260


def test_set_training_mode_sets_every_modules_flag_as_train_does():
    from sb3_contcontrol import ADHDP

    model = ADHDP("MlpPolicy", "ThesisTracking-v0", **ADHDP.presets["replay"])
    policy = model.policy
    for mode in (False, True, False):
        policy.set_training_mode(mode)
        assert all(module.training is mode for module in policy.modules())

    class Custom(nn.Tanh):
        def train(self, mode=True):  # a module with its own train(): the recursive walk is kept
            self.seen = mode
            return super().train(mode)

    model = ADHDP("MlpPolicy", "ThesisTracking-v0", policy_kwargs={"activation_fn": Custom})
    model.policy.set_training_mode(False)
    model.policy.set_training_mode(True)
    assert "_training_flag_modules" not in vars(model.policy)
    assert all(module.seen is True for module in model.policy.modules() if isinstance(module, Custom))


def test_adams_foreach_default_learns_the_numbers_of_its_per_tensor_loop():
    from sb3_contcontrol import CAI

    trained = []
    for optimizer_kwargs in (None, {"foreach": False}):
        settings = {**CAI.presets["replay"], "learning_starts": 50, "batch_size": 32}
        model = CAI("MlpPolicy", "ThesisTracking-v0", seed=3, policy_kwargs={"optimizer_kwargs": optimizer_kwargs},
                    **settings)  # fmt: skip
        trained.append(list(model.learn(300).policy.parameters()))
    assert model.policy.optimizer_kwargs == {"foreach": False}
    for a, b in zip(*trained, strict=True):
        assert th.equal(a, b)


@pytest.mark.parametrize("env_id", ["ThesisTracking-v0", "Pendulum-v1"])
def test_greedy_action_is_predicts_deterministic_action(env_id):
    import gymnasium as gym
    import numpy as np

    from sb3_contcontrol import ADHDP, CAI, InterpolatingActors, WireFitting

    for algorithm in (WireFitting, ADHDP, InterpolatingActors, CAI):
        model = algorithm("MlpPolicy", env_id, seed=0, **algorithm.presets["thesis"])
        model.learn(300)
        env = gym.make(env_id)
        observation, _ = env.reset(seed=1)
        for _ in range(50):
            action = model.greedy_action(observation)
            assert np.array_equal(action, model.predict(observation, deterministic=True)[0]), algorithm.__name__
            observation, *_ = env.step(action)
