"""Wire Fitting's interpolation and learning rule (thesis 3.4.1): the closed-form partial derivatives,
the interpolation's shape, the greedy action and the thesis-mode update."""

import numpy as np
import pytest
import torch as th
from helpers import (
    assert_polyak_step,
    discount_samples,
    feed,
    online_model,
    replay_model,
    shift_parameters,
    snapshot,
    tensor,
)

from sb3_contcontrol import WireFitting
from sb3_contcontrol.wire_fitting import wire_interpolation

EPS = 1e-6


def closed_form_partials(wire_actions, wire_values, action, c, eps):
    """The thesis's ∂Q/∂a_j and ∂Q/∂q_j, written out from its formulas (one state)."""
    q_max = wire_values.max()
    distances = ((action - wire_actions) ** 2).sum(axis=1) + c * (q_max - wire_values) + eps
    weighted_sum = (wire_values / distances).sum()
    norm = (1.0 / distances).sum()
    denominator = (norm * distances) ** 2
    d_q_d_actions = 2 * (weighted_sum - norm * wire_values)[:, None] * (wire_actions - action) / denominator[:, None]
    d_q_d_values = (norm * (distances + wire_values * c) - weighted_sum * c) / denominator
    return d_q_d_actions, d_q_d_values


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("c", [0.01, 0.3])
def test_autograd_equals_the_closed_form_partial_derivatives(seed, c):
    rng = np.random.default_rng(seed)
    n_wires, action_dim = 6, 2
    wire_actions = rng.uniform(-1, 1, (n_wires, action_dim))
    wire_values = rng.normal(0, 1, n_wires)
    action = rng.uniform(-1, 1, action_dim)

    actions_t = th.tensor(wire_actions[None], dtype=th.float64, requires_grad=True)
    values_t = th.tensor(wire_values[None], dtype=th.float64, requires_grad=True)
    q_value = wire_interpolation(actions_t, values_t, th.tensor(action[None]), c, EPS)
    grad_actions, grad_values = th.autograd.grad(q_value.sum(), (actions_t, values_t))

    want_actions, want_values = closed_form_partials(wire_actions, wire_values, action, c, EPS)
    np.testing.assert_allclose(grad_actions[0].numpy(), want_actions, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(grad_values[0].numpy(), want_values, rtol=1e-9, atol=1e-12)
    # The partials are not trivially zero: the closed form has something to agree with.
    assert np.abs(want_actions).max() > 1e-3 and np.abs(want_values).max() > 1e-3


def test_interpolation_passes_through_each_wire_when_c_is_small():
    wire_actions = th.tensor([-0.9, -0.4, 0.1, 0.5, 0.8], dtype=th.float64).view(1, 5, 1)
    wire_values = th.tensor([[0.3, -1.2, 0.9, 0.1, -0.5]], dtype=th.float64)
    for i in range(5):
        q_value = wire_interpolation(wire_actions, wire_values, wire_actions[:, i], 1e-6, 1e-9)
        assert float(q_value) == pytest.approx(float(wire_values[0, i]), abs=1e-3)
    # With a large c the interpolation is pulled toward the mean instead.
    worst = int(wire_values.argmin())
    smooth = wire_interpolation(wire_actions, wire_values, wire_actions[:, worst], 10.0, 1e-9)
    assert float(smooth) > float(wire_values[0, worst]) + 0.05


@pytest.mark.parametrize("seed", range(3))
def test_maximum_over_a_dense_grid_lies_at_the_best_wire(seed):
    rng = np.random.default_rng(seed)
    wire_actions = th.tensor(rng.uniform(-1, 1, (1, 7, 1)))
    wire_values = th.tensor(rng.normal(0, 1, (1, 7)))
    grid = th.linspace(-1, 1, 4001, dtype=th.float64).view(-1, 1)
    q_values = wire_interpolation(
        wire_actions.expand(len(grid), -1, -1), wire_values.expand(len(grid), -1), grid, 0.01, EPS
    )
    best = int(wire_values.argmax())
    assert float(grid[q_values.argmax()]) == pytest.approx(float(wire_actions[0, best, 0]), abs=1e-3)
    assert float(q_values.max()) <= float(wire_values.max()) + 1e-9


def test_greedy_action_is_the_best_wire_action():
    model = online_model(WireFitting, env_id="ThesisTracking-v0")
    observations = np.random.default_rng(0).uniform(-1, 1, (16, 4)).astype(np.float32)
    with th.no_grad():
        wire_actions, wire_values = model.q_net(th.as_tensor(observations))
    best = wire_values.argmax(dim=1)
    expected = wire_actions[th.arange(16), best].numpy()
    actions, _ = model.predict(observations, deterministic=True)
    np.testing.assert_allclose(actions, model.policy.unscale_action(expected), rtol=1e-5)
    assert len(set(best.tolist())) > 1  # different states pick different wires
    # The same through the closed form, which exploration and greedy_action use.
    assert model._wire_forms is not None
    np.testing.assert_allclose(model._greedy_scaled_action(th.as_tensor(observations)).numpy(), expected, rtol=1e-5)


S = [0.1, -0.2, 0.3, 0.05]
S_NEXT = [0.12, -0.1, 0.25, 0.0]
A = [0.4]


@pytest.mark.parametrize("terminal", [False, True])
@pytest.mark.parametrize("share_network", [True, False])
def test_thesis_mode_update_is_td_error_times_gradient_of_the_interpolation(terminal, share_network):
    model = online_model(WireFitting, learning_rate=0.05, policy_kwargs={"share_network": share_network})
    before = snapshot(model.q_net)
    with th.no_grad():
        next_best = float(before(tensor(S_NEXT))[1].max())
        q_before = float(before.q_value(tensor(S), tensor(A)))
    target = 0.3 + (0.0 if terminal else model.gamma * next_best)
    feed(model, S, A, 0.3, S_NEXT, terminal=terminal)
    model.train(1, 1)
    grads = th.autograd.grad(before.q_value(tensor(S), tensor(A)), list(before.parameters()))
    for old, grad, new in zip(before.parameters(), grads, model.q_net.parameters(), strict=True):
        th.testing.assert_close(new, old + 0.05 * (target - q_before) * grad)
    with th.no_grad():
        q_after = float(model.q_net.q_value(tensor(S), tensor(A)))
    assert abs(target - q_after) < abs(target - q_before)


@pytest.mark.parametrize("reward", [30.0, -30.0, 0.3])
def test_thesis_mode_td_error_clip_steps_with_the_clipped_td_error(reward):
    """With td_error_clip = c the update is θ + α clip(δ, -c, c) ∂Q(s, a)/∂θ: a large δ moves the wires as far
    as δ = ±c would, a small one as without the clip."""
    model = online_model(WireFitting, learning_rate=0.05, td_error_clip=0.5)
    before = snapshot(model.q_net)
    with th.no_grad():
        td_error = reward + model.gamma * float(before(tensor(S_NEXT))[1].max())
        td_error -= float(before.q_value(tensor(S), tensor(A)))
    feed(model, S, A, reward, S_NEXT)
    model.train(1, 1)
    grads = th.autograd.grad(before.q_value(tensor(S), tensor(A)), list(before.parameters()))
    clipped = float(np.clip(td_error, -0.5, 0.5))
    assert (abs(td_error) > 0.5) is (reward != 0.3)
    for old, grad, new in zip(before.parameters(), grads, model.q_net.parameters(), strict=True):
        th.testing.assert_close(new, old + 0.05 * clipped * grad)


def test_replay_mode_td_error_clip_is_the_huber_loss_gradient():
    """In replay mode the clip is the Huber loss: the SGD step is θ + α clip(δ, -c, c) ∂Q/∂θ (one sample)."""
    model = replay_model(WireFitting, [(S, A, 30.0, S_NEXT, False)], tau=0.005, td_error_clip=0.5)
    before, target_net = snapshot(model.q_net), snapshot(model.q_net_target)
    model.train(gradient_steps=1, batch_size=1)
    with th.no_grad():
        td_error = 30.0 + model.gamma * float(target_net(tensor(S_NEXT))[1].max())
        td_error -= float(before.q_value(tensor(S), tensor(A)))
    assert td_error > 0.5
    grads = th.autograd.grad(before.q_value(tensor(S), tensor(A)), list(before.parameters()))
    for old, grad, new in zip(before.parameters(), grads, model.q_net.parameters(), strict=True):
        th.testing.assert_close(new, old + 0.05 * 0.5 * grad)


def test_separate_networks_for_actions_and_values():
    shared = online_model(WireFitting, policy_kwargs={"share_network": True, "n_wires": 4})
    separate = online_model(WireFitting, policy_kwargs={"share_network": False, "n_wires": 4})
    assert hasattr(shared.q_net, "wire_net") and not hasattr(shared.q_net, "action_net")
    assert hasattr(separate.q_net, "action_net") and hasattr(separate.q_net, "value_net")
    with th.no_grad():
        wire_actions, wire_values = separate.q_net(tensor(S))
    assert wire_actions.shape == (1, 4, 1) and wire_values.shape == (1, 4)
    assert float(wire_actions.abs().max()) <= 1.0


def test_the_network_interpolates_with_its_own_c_and_eps():
    # c and ε far apart, so that swapping them changes Q; Q(s, a) written out from the thesis's formula.
    c, eps = 0.3, 0.05
    model = online_model(WireFitting, policy_kwargs={"smoothing": c, "interpolation_eps": eps, "n_wires": 5})
    with th.no_grad():
        wire_actions, wire_values = model.q_net(tensor(S))
        got = float(model.q_net.q_value(tensor(S), tensor(A)))
    actions, values = wire_actions[0].double().numpy(), wire_values[0].double().numpy()
    distances = ((np.asarray(A) - actions) ** 2).sum(axis=1) + c * (values.max() - values) + eps
    want = (values / distances).sum() / (1.0 / distances).sum()
    swapped = ((np.asarray(A) - actions) ** 2).sum(axis=1) + eps * (values.max() - values) + c
    assert abs(want - (values / swapped).sum() / (1.0 / swapped).sum()) > 1e-4
    assert got == pytest.approx(want, rel=1e-5)


def test_the_policys_relative_smoothing_and_activation_reach_its_wire_network():
    policy_kwargs = {"relative_smoothing": True, "smoothing": 0.3, "activation_fn": th.nn.ReLU, "n_wires": 5}
    model = online_model(WireFitting, policy_kwargs=policy_kwargs)
    assert any(isinstance(module, th.nn.ReLU) for module in model.q_net.modules())
    with th.no_grad():
        wire_actions, wire_values = model.q_net(tensor(S))
        got = model.q_net.q_value(tensor(S), tensor(A))
        relative = wire_interpolation(wire_actions, wire_values, tensor(A), 0.3, EPS, relative_smoothing=True)
        plain = wire_interpolation(wire_actions, wire_values, tensor(A), 0.3, EPS)
    assert model.q_net.interpolation_eps == EPS
    th.testing.assert_close(got, relative)
    assert abs(float(got - plain)) > 1e-4


def test_relative_smoothing_is_c_over_the_spread_held_constant():
    rng = np.random.default_rng(3)
    wire_actions = th.tensor(rng.uniform(-1, 1, (1, 6, 2)), dtype=th.float64, requires_grad=True)
    wire_values = th.tensor(rng.normal(0, 50, (1, 6)), dtype=th.float64, requires_grad=True)
    action = th.tensor(rng.uniform(-1, 1, (1, 2)))
    spread = float((wire_values.max() - wire_values.min()).detach())
    relative = wire_interpolation(wire_actions, wire_values, action, 0.3, EPS, relative_smoothing=True)
    plain = wire_interpolation(wire_actions, wire_values, action, 0.3 / (spread + EPS), EPS)
    th.testing.assert_close(relative, plain)
    for a, b in zip(
        th.autograd.grad(relative.sum(), (wire_actions, wire_values)),
        th.autograd.grad(plain.sum(), (wire_actions, wire_values)),
        strict=True,
    ):
        th.testing.assert_close(a, b)
    unscaled = wire_interpolation(wire_actions, wire_values, action, 0.3, EPS)
    assert abs(float((unscaled - relative).detach())) > 1e-3


def test_advantage_learning_target_in_thesis_mode():
    k = 0.25
    model = online_model(WireFitting, learning_rate=0.05, advantage_scaling=k)
    before = snapshot(model.q_net)
    with th.no_grad():
        best_here = float(before(tensor(S))[1].max())
        best_next = float(before(tensor(S_NEXT))[1].max())
        q_before = float(before.q_value(tensor(S), tensor(A)))
    target = best_here + (0.3 + model.gamma * best_next - best_here) / k
    feed(model, S, A, 0.3, S_NEXT)
    model.train(1, 1)
    grads = th.autograd.grad(before.q_value(tensor(S), tensor(A)), list(before.parameters()))
    for old, grad, new in zip(before.parameters(), grads, model.q_net.parameters(), strict=True):
        th.testing.assert_close(new, old + 0.05 * (target - q_before) * grad)


def test_thesis_mode_target_network_bootstraps_and_follows_by_polyak():
    model = online_model(WireFitting, learning_rate=0.05, online_target_tau=0.1)
    assert model.q_net_target is not None
    with th.no_grad():
        for parameter in model.q_net_target.parameters():
            parameter.mul_(0.5)  # the target copy now differs from the online network
    before, target_before = snapshot(model.q_net), snapshot(model.q_net_target)
    with th.no_grad():
        best_next = float(target_before(tensor(S_NEXT))[1].max())
        q_before = float(before.q_value(tensor(S), tensor(A)))
    feed(model, S, A, 0.3, S_NEXT)
    model.train(1, 1)
    grads = th.autograd.grad(before.q_value(tensor(S), tensor(A)), list(before.parameters()))
    for old, grad, new in zip(before.parameters(), grads, model.q_net.parameters(), strict=True):
        th.testing.assert_close(new, old + 0.05 * (0.3 + model.gamma * best_next - q_before) * grad)
    for old_target, new, new_target in zip(
        target_before.parameters(), model.q_net.parameters(), model.q_net_target.parameters(), strict=True
    ):
        th.testing.assert_close(new_target, 0.9 * old_target + 0.1 * new)
    plain = online_model(WireFitting)
    assert plain.q_net_target is None  # the thesis: no target network


@pytest.mark.parametrize("done", [True, False])
def test_replay_mode_target_uses_the_target_network_the_samples_discount_and_stops_at_terminals(done):
    model = replay_model(WireFitting, [(S, A, 0.3, S_NEXT, done)], tau=0.005, n_steps=3)
    assert model.q_net_target is not None
    discount_samples(model, 0.5)  # an n-step sample's own discount: the target must use it, not γ
    shift_parameters(model.q_net_target, 0.3)  # the target network now differs from the online one
    with th.no_grad():
        best_next = float(model.q_net_target(tensor(S_NEXT))[1].max())
        online_best_next = float(model.q_net(tensor(S_NEXT))[1].max())
    assert abs(best_next - online_best_next) > 0.05
    target = 0.3 + (0.0 if done else 0.5 * best_next)
    before = snapshot(model.q_net)
    model.train(gradient_steps=1, batch_size=4)
    q_before = before.q_value(tensor(S), tensor(A))
    grads = th.autograd.grad(q_before, list(before.parameters()))
    # SGD on ½ mean (target - Q(s, a))² over four copies of one transition: θ + α (target - Q(s, a)) ∂Q/∂θ.
    for old, grad, new in zip(before.parameters(), grads, model.q_net.parameters(), strict=True):
        th.testing.assert_close(new, old + 0.05 * (target - float(q_before.detach())) * grad)


def test_replay_mode_target_network_follows_by_polyak():
    """After each gradient step the target wire network moves a fraction τ toward the online one."""
    model = replay_model(WireFitting, [(S, A, 0.3, S_NEXT, False)], tau=0.25)
    assert_polyak_step(model, [(model.q_net, model.q_net_target)], 0.25)


@pytest.mark.parametrize("advantage_scaling", [1.0, 0.5])
def test_replay_mode_minibatch_of_different_transitions_takes_each_samples_own_target(advantage_scaling):
    """Two different transitions in the buffer: the SGD step on ½ mean (target_i - Q(s_i, a_i))² is
    θ + α mean_i (target_i - Q(s_i, a_i)) ∂Q(s_i, a_i)/∂θ, each target from its own sample's s' (and, in
    advantage learning, its own s): max over the wires of one state, not of the whole minibatch."""
    transitions = [(S, A, 0.3, S_NEXT, False), ([-0.4, 0.3, -0.2, 0.1], [-0.5], -0.2, [-0.3, 0.2, -0.1, 0.2], False)]
    model = replay_model(WireFitting, transitions, tau=0.005, advantage_scaling=advantage_scaling)
    shift_parameters(model.q_net_target, 0.3)
    sample, batches = model._sample_replay, []
    model._sample_replay = lambda batch_size: batches.append(sample(batch_size)) or batches[-1]
    before, target_net = snapshot(model.q_net), snapshot(model.q_net_target)
    model.train(gradient_steps=1, batch_size=6)
    data = batches[0]
    assert len({float(reward) for reward in data.rewards}) == 2  # both transitions are in the minibatch
    q_before = before.q_value(data.observations, data.actions)
    with th.no_grad():
        targets = []
        for i in range(len(data.rewards)):
            best_next = float(target_net(data.next_observations[i : i + 1])[1].max())
            q_target = float(data.rewards[i]) + model.gamma * best_next
            best_here = float(before(data.observations[i : i + 1])[1].max())
            targets.append(best_here + (q_target - best_here) / advantage_scaling)
    errors = th.tensor(targets).view(-1, 1) - q_before.detach()
    grads = th.autograd.grad(q_before, list(before.parameters()), grad_outputs=errors / len(targets))
    for old, grad, new in zip(before.parameters(), grads, model.q_net.parameters(), strict=True):
        th.testing.assert_close(new, old + 0.05 * grad)
