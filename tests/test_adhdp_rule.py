"""ADHDP's learning rule (thesis 3.4.2, eq. 3.5) and its critic's target."""

import numpy as np
import pytest
import torch as th
from helpers import (
    assert_polyak_step,
    discount_samples,
    feed,
    online_model,
    output_layer,
    replay_model,
    shift_parameters,
    snapshot,
    tensor,
)

from sb3_contcontrol import ADHDP, CAI

S = [0.1, -0.2, 0.3, 0.05]
S_NEXT = [0.12, -0.1, 0.25, 0.0]
A = [0.7]


def test_actor_update_is_dq_da_times_da_dtheta():
    model = online_model(ADHDP, learning_rate=0.02, actor_learning_rate=0.05)
    actor_before = snapshot(model.actor)
    feed(model, S, A, 0.2, S_NEXT)
    model.train(1, 1)
    # The critic is updated first; the actor then climbs the updated critic.
    policy_action = actor_before(tensor(S))
    action = policy_action.detach().requires_grad_(True)
    (dq_da,) = th.autograd.grad(model.critic(tensor(S), action), action)
    da_dtheta_times_dq_da = th.autograd.grad(policy_action, list(actor_before.parameters()), grad_outputs=dq_da)
    for before, step, after in zip(
        actor_before.parameters(), da_dtheta_times_dq_da, model.actor.parameters(), strict=True
    ):
        th.testing.assert_close(after, before + 0.05 * step)
        assert not th.equal(after, before)


def critic_step(model, critic_before, td_error, learning_rate):
    q_value = critic_before(tensor(S), tensor(A))
    grads = th.autograd.grad(q_value, list(critic_before.parameters()))
    for before, grad, after in zip(critic_before.parameters(), grads, model.critic.parameters(), strict=True):
        th.testing.assert_close(after, before + learning_rate * td_error * grad)


def q(model, obs, action):
    with th.no_grad():
        return float(model.critic(tensor(obs), tensor(action)))


def test_critic_target_is_r_plus_gamma_q_of_next_state_and_actor_action():
    model = online_model(ADHDP, learning_rate=0.02, actor_update_probability=0.0)
    critic_before = snapshot(model.critic)
    with th.no_grad():
        next_action = model.actor(tensor(S_NEXT)).clamp(-1, 1)
    target = 0.2 + model.gamma * q(model, S_NEXT, next_action)
    feed(model, S, A, 0.2, S_NEXT)
    td_error = target - q(model, S, A)
    model.train(1, 1)
    critic_step(model, critic_before, td_error, 0.02)


def store(model, terminal_info):
    """Collect one transition through the algorithm's own storage, ending the episode as told."""
    model._last_obs = np.asarray(S, dtype=np.float32).reshape(1, -1)
    infos = [{"terminal_observation": np.asarray(S_NEXT, dtype=np.float32), **terminal_info}]
    reset_obs = np.zeros((1, 4), dtype=np.float32)
    action = np.asarray([A], dtype=np.float32)
    model._store_transition(None, action, reset_obs, np.array([0.2]), np.array([True]), infos)


def test_terminal_state_is_not_bootstrapped_but_truncation_is():
    for truncated in (False, True):
        model = online_model(ADHDP, learning_rate=0.02, actor_update_probability=0.0)
        critic_before = snapshot(model.critic)
        store(model, {"TimeLimit.truncated": truncated})
        with th.no_grad():
            next_q = q(model, S_NEXT, model.actor(tensor(S_NEXT)).clamp(-1, 1))
        target = 0.2 + (model.gamma * next_q if truncated else 0.0)
        td_error = target - q(model, S, A)
        model.train(1, 1)
        critic_step(model, critic_before, td_error, 0.02)


def test_cai_uses_the_same_terminal_handling():
    model = online_model(CAI)
    store(model, {"TimeLimit.truncated": True})
    assert model._online_transition[4][0] == 0.0  # truncated: bootstrap
    np.testing.assert_array_equal(model._online_transition[3][0], np.asarray(S_NEXT, dtype=np.float32))
    store(model, {"TimeLimit.truncated": False})
    assert model._online_transition[4][0] == 1.0  # terminal: no bootstrap


def test_replay_mode_critic_target_uses_target_networks():
    model = ADHDP("MlpPolicy", "ThesisCartPole-v0", learning_starts=0, seed=0)
    assert model.actor_target is not None and model.critic_target is not None
    no_targets = ADHDP("MlpPolicy", "ThesisCartPole-v0", tau=None, seed=0)
    assert no_targets.actor_target is None and no_targets.critic_target is None
    thesis = ADHDP("MlpPolicy", "ThesisCartPole-v0", **ADHDP.presets["thesis"])
    assert thesis.critic_target is None and thesis.online


def push_actor_out_of_range(model, bias=3.0):
    """A(s) ≈ bias for every state: outside the action range [-1, 1]."""
    with th.no_grad():
        layer = output_layer(model.actor)
        layer.weight.mul_(0.01)
        layer.bias.fill_(bias)


LINEAR = {"actor_output": "linear"}  # the thesis's actor, whose output can leave the action range


@pytest.mark.parametrize("bound", [1.0, -1.0])
@pytest.mark.parametrize("actor_gradient", ["raw", "clipped", "straight_through"])
def test_actor_gradient_outside_the_range(actor_gradient, bound):
    model = online_model(
        ADHDP, learning_rate=0.02, actor_learning_rate=0.05, actor_gradient=actor_gradient, policy_kwargs=LINEAR
    )
    push_actor_out_of_range(model, bias=1.5 * bound)  # inside ±2: a bound moved to ±2 would show
    actor_before = snapshot(model.actor)
    feed(model, S, A, 0.2, S_NEXT)
    model.train(1, 1)
    policy_action = actor_before(tensor(S))
    assert 1.25 < float(policy_action.detach()) * bound < 1.75
    # ∂Q/∂a at A(s) itself (the thesis), at clip(A(s)) = ±1 (straight through), or zero (clipped).
    at = {"raw": policy_action.detach(), "straight_through": th.full_like(policy_action, bound)}.get(actor_gradient)
    for before, after in zip(actor_before.parameters(), model.actor.parameters(), strict=True):
        if at is None:
            assert th.equal(after, before)
    if at is None:
        return
    action = at.clone().requires_grad_(True)
    (dq_da,) = th.autograd.grad(model.critic(tensor(S), action), action)
    steps = th.autograd.grad(policy_action, list(actor_before.parameters()), grad_outputs=dq_da)
    for before, step, after in zip(actor_before.parameters(), steps, model.actor.parameters(), strict=True):
        th.testing.assert_close(after, before + 0.05 * step)
    assert any(not th.equal(a, b) for a, b in zip(actor_before.parameters(), model.actor.parameters(), strict=True))


@pytest.mark.parametrize("bound", [1.0, -1.0])
def test_bootstrap_action_is_clipped_in_the_target(bound):
    model = online_model(ADHDP, learning_rate=0.02, actor_update_probability=0.0, policy_kwargs=LINEAR)
    push_actor_out_of_range(model, bias=3.0 * bound)
    critic_before = snapshot(model.critic)
    target = 0.2 + model.gamma * q(model, S_NEXT, [bound])  # Q(s', clip(A(s'))) with A(s') ≈ ±3
    assert abs(q(model, S_NEXT, [3.0 * bound]) - q(model, S_NEXT, [bound])) > 1e-3
    feed(model, S, A, 0.2, S_NEXT)
    td_error = target - q(model, S, A)
    model.train(1, 1)
    critic_step(model, critic_before, td_error, 0.02)


@pytest.mark.parametrize("bound", [1.0, -1.0])
@pytest.mark.parametrize("done", [True, False])
def test_replay_mode_target_uses_the_target_networks_clips_and_stops_at_terminals(done, bound):
    model = replay_model(ADHDP, [(S, A, 0.2, S_NEXT, done)], actor_update_probability=0.0, policy_kwargs=LINEAR)
    with th.no_grad():
        output_layer(model.actor_target).bias.fill_(3.0 * bound)  # A_target(s') ≈ ±3, clipped to ±1 in the target
    shift_parameters(model.critic_target, 0.3)
    with th.no_grad():
        next_q = float(model.critic_target(tensor(S_NEXT), model.actor_target(tensor(S_NEXT)).clamp(-1, 1)))
        unclipped = float(model.critic_target(tensor(S_NEXT), model.actor_target(tensor(S_NEXT))))
        online = float(model.critic(tensor(S_NEXT), model.actor(tensor(S_NEXT)).clamp(-1, 1)))
    assert abs(next_q - unclipped) > 1e-3 and abs(next_q - online) > 0.1
    target = 0.2 + (0.0 if done else model.gamma * next_q)
    critic_before = snapshot(model.critic)
    td_error = target - q(model, S, A)
    model.train(gradient_steps=1, batch_size=4)
    critic_step(model, critic_before, td_error, 0.05)


def test_replay_mode_actor_ascends_q_of_its_own_action():
    """Replay mode's actor step (SGD here) on -mean Q(s, A(s)): θ_A ← θ_A + β ∂Q(s, A(s))/∂θ_A, with the critic
    as its own step left it (a minibatch of four copies of one transition: the mean is one sample's)."""
    model = replay_model(ADHDP, [(S, A, 0.2, S_NEXT, False)], actor_learning_rate=0.05)
    actor_before = snapshot(model.actor)
    model.train(gradient_steps=1, batch_size=4)
    q_value = model.critic(tensor(S), actor_before(tensor(S)))
    grads = th.autograd.grad(q_value, list(actor_before.parameters()))
    for before, grad, after in zip(actor_before.parameters(), grads, model.actor.parameters(), strict=True):
        th.testing.assert_close(after, before + 0.05 * grad)
    assert any(grad.abs().max() > 1e-4 for grad in grads)


def test_replay_mode_target_networks_follow_by_polyak():
    """After each gradient step both targets move a fraction τ toward their networks."""
    model = replay_model(ADHDP, [(S, A, 0.2, S_NEXT, False)], tau=0.25, actor_learning_rate=0.05)
    assert_polyak_step(model, [(model.critic, model.critic_target), (model.actor, model.actor_target)], 0.25)


def test_the_actor_output_is_tanh_by_default_and_linear_by_name():
    tanh = online_model(ADHDP)
    push_actor_out_of_range(tanh)
    with th.no_grad():
        assert float(tanh.actor(tensor(S))) == pytest.approx(np.tanh(3.0), abs=0.01)
    linear = online_model(ADHDP, policy_kwargs=LINEAR)
    push_actor_out_of_range(linear)
    with th.no_grad():
        assert float(linear.actor(tensor(S))) == pytest.approx(3.0, abs=0.1)
    with pytest.raises(ValueError, match="actor_output='sigmoid'.*tanh.*linear"):
        ADHDP("MlpPolicy", "ThesisCartPole-v0", policy_kwargs={"actor_output": "sigmoid"})


def test_hidden_units_are_tanh_in_thesis_mode_and_relu_in_replay_mode_unless_named(tmp_path):
    from torch import nn

    from sb3_contcontrol import InterpolatingActors

    def units(model):
        return {type(layer) for layer in model.actor.modules()} & {nn.ReLU, nn.Tanh}

    assert ADHDP("MlpPolicy", "ThesisTracking-v0").policy.activation_fn is nn.ReLU
    assert units(ADHDP("MlpPolicy", "ThesisTracking-v0")) == {nn.ReLU, nn.Tanh}  # tanh: the output layer
    assert ADHDP("MlpPolicy", "ThesisTracking-v0", **ADHDP.presets["thesis"]).policy.activation_fn is nn.Tanh
    named = {"activation_fn": nn.Tanh}
    model = ADHDP("MlpPolicy", "ThesisTracking-v0", policy_kwargs=named)
    assert model.policy.activation_fn is nn.Tanh and named == {"activation_fn": nn.Tanh}  # the user's dict untouched
    assert InterpolatingActors("MlpPolicy", "ThesisTracking-v0").policy.activation_fn is nn.Tanh
    relu = ADHDP("MlpPolicy", "ThesisTracking-v0")
    relu.save(tmp_path / "relu")
    assert ADHDP.load(tmp_path / "relu").policy.activation_fn is nn.ReLU


def test_each_update_is_counted():
    model = online_model(ADHDP)
    for _ in range(3):
        feed(model, S, A, 0.2, S_NEXT)
        model.train(1, 1)
    assert model._n_updates == 3
    replay = replay_model(ADHDP, [(S, A, 0.2, S_NEXT, False)])
    replay.train(gradient_steps=2, batch_size=4)
    assert replay._n_updates == 2


def test_n_step_returns_bootstrap_with_the_buffers_discount():
    from stable_baselines3.common.buffers import NStepReplayBuffer

    model = replay_model(ADHDP, [(S, A, 0.2, S_NEXT, False)], actor_update_probability=0.0, n_steps=3)
    assert isinstance(model.replay_buffer, NStepReplayBuffer) and model.replay_buffer.n_steps == 3
    discount_samples(model, 0.5)  # an n-step sample's own discount: the target must use it, not γ
    shift_parameters(model.critic_target, 0.3)
    with th.no_grad():
        next_q = float(model.critic_target(tensor(S_NEXT), model.actor_target(tensor(S_NEXT)).clamp(-1, 1)))
    assert abs(next_q) > 0.05
    target = 0.2 + 0.5 * next_q
    critic_before = snapshot(model.critic)
    td_error = target - q(model, S, A)
    model.train(gradient_steps=1, batch_size=1)
    critic_step(model, critic_before, td_error, 0.05)


def test_n_steps_is_checked_at_construction():
    with pytest.raises(ValueError, match="n_steps=0 is out of range: expected an integer >= 1"):
        ADHDP("MlpPolicy", "ThesisCartPole-v0", n_steps=0)
    with pytest.raises(ValueError, match="n_steps=3 needs replay mode"):
        ADHDP("MlpPolicy", "ThesisCartPole-v0", online=True, n_steps=3)
