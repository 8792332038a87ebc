"""Interpolating Actors (thesis 3.4.3): the interpolation, the normalised-target rule (eq. 3.7)
and the plain gradient rule (eq. 3.6), checked against the thesis's closed forms."""

import numpy as np
import pytest
import torch as th
from helpers import feed, online_model, replay_model, snapshot, tensor

from sb3_contcontrol import InterpolatingActors

S = [0.1, -0.2, 0.3, 0.05]
S_NEXT = [0.12, -0.1, 0.25, 0.0]
A = [0.3]


@pytest.mark.parametrize("weight_function", ["exp", "square"])
@pytest.mark.parametrize("points", [2, 3, 7])
def test_action_is_a_convex_combination_of_fixed_values(weight_function, points):
    model = online_model(
        InterpolatingActors,
        env_id="ThesisTracking-v0",
        policy_kwargs={"interpolation_points": points, "weight_function": weight_function},
    )
    actor = model.actor
    np.testing.assert_allclose(actor.action_values.numpy(), np.linspace(-1, 1, points), atol=1e-7)
    observations = th.as_tensor(np.random.default_rng(0).uniform(-1, 1, (32, 4)).astype(np.float32))
    with th.no_grad():
        y = actor.outputs(observations)
        f_y = actor.f(y)
        weights = f_y / f_y.sum(dim=2, keepdim=True)
        actions = actor(observations)
    assert y.shape == (32, 2, points)
    expected_f = th.exp(y) if weight_function == "exp" else y**2
    th.testing.assert_close(f_y, expected_f)
    assert bool((weights >= 0).all())
    th.testing.assert_close(weights.sum(dim=2), th.ones(32, 2))
    th.testing.assert_close(actions, (weights * actor.action_values).sum(dim=2))
    assert float(actions.abs().max()) <= 1.0


def linear_model(weight_function="exp", rule="normalized", points=3, **kwargs):
    """A model whose actor is one linear layer y = W s + b (no hidden layer): a small hand-built network."""
    return online_model(
        InterpolatingActors,
        actor_rule=rule,
        policy_kwargs={
            "interpolation_points": points,
            "weight_function": weight_function,
            "net_arch": {"pi": [], "qf": [16]},
        },
        **kwargs,
    )


def dq_da(critic, obs, action):
    action = th.as_tensor(action, dtype=th.float32).view(1, 1).requires_grad_(True)
    (grad,) = th.autograd.grad(critic(tensor(obs), action), action)
    return float(grad)


def one_update(weight_function, rule, beta, mode="thesis"):
    """Train a linear-actor model on one transition (thesis mode, or replay mode with plain SGD on a
    buffer holding only it); return the layer, its parameters before, and the thesis's quantities at s
    written out by hand: y = W s + b, f(y), f'(y), v, A, and ∂Q/∂A."""
    if mode == "thesis":
        model = linear_model(weight_function, rule=rule, learning_rate=0.01, actor_learning_rate=beta)
        feed(model, S, A, 0.5, S_NEXT)
    else:
        policy_kwargs = {
            "interpolation_points": 3,
            "weight_function": weight_function,
            "net_arch": {"pi": [], "qf": [16]},
        }
        model = replay_model(
            InterpolatingActors,
            [(S, A, 0.5, S_NEXT, False)],
            learning_rate=0.01,
            actor_learning_rate=beta,
            actor_rule=rule,
            policy_kwargs=policy_kwargs,
        )
    (layer,) = [m for m in model.actor.mu if isinstance(m, th.nn.Linear)]
    w_before, b_before = layer.weight.detach().double().clone(), layer.bias.detach().double().clone()
    model.train(1, 1 if mode == "thesis" else 4)
    s = th.tensor(S, dtype=th.float64)
    y = w_before @ s + b_before
    f = th.exp(y) if weight_function == "exp" else y**2
    f_prime = th.exp(y) if weight_function == "exp" else 2 * y
    v = th.linspace(-1, 1, 3, dtype=th.float64)
    action = float((f * v).sum() / f.sum())
    gradient = dq_da(model.critic, S, action)  # the critic has already taken its step, as in ADHDP
    return model, layer, w_before, b_before, s, f, f_prime, v, action, gradient


def assert_step(layer, w_before, b_before, s, step):
    th.testing.assert_close(layer.weight.detach().double(), w_before + th.outer(step, s), rtol=1e-5, atol=1e-7)
    th.testing.assert_close(layer.bias.detach().double(), b_before + step, rtol=1e-5, atol=1e-7)
    assert float(step.abs().max()) > 1e-5


@pytest.mark.parametrize("mode", ["thesis", "replay"])
@pytest.mark.parametrize("weight_function", ["exp", "square"])
def test_normalized_rule_equals_the_closed_form_of_eq_3_7(weight_function, mode):
    beta = 0.1
    model, layer, w_before, b_before, s, f, f_prime, v, action, gradient = one_update(
        weight_function, "normalized", beta, mode
    )
    # target_j = f(y_j) + ∂Q/∂f(y_j), with ∂Q/∂f(y_j) = ∂Q/∂A (v_j - A) / Σ f; scaled to sum 1.
    target = (f + gradient * (v - action) / f.sum()).clamp_min(model.min_target)
    scaled = target / target.sum()
    assert_step(layer, w_before, b_before, s, beta * (scaled - f) * f_prime)


@pytest.mark.parametrize("mode", ["thesis", "replay"])
@pytest.mark.parametrize("weight_function", ["exp", "square"])
def test_gradient_rule_equals_the_closed_form_of_eq_3_6(weight_function, mode):
    beta = 0.1
    _, layer, w_before, b_before, s, f, f_prime, v, action, gradient = one_update(
        weight_function, "gradient", beta, mode
    )
    # eq. 3.6: ∂Q/∂y_i = ∂Q/∂A · f'(y_i) (v_i - A) / Σ_j f(y_j)
    assert_step(layer, w_before, b_before, s, beta * gradient * f_prime * (v - action) / f.sum())


@pytest.mark.parametrize("start_sum", [0.2, 5.0])
def test_normalized_rule_pulls_the_sum_of_f_toward_one(start_sum):
    def prepared(rule):
        model = linear_model("exp", rule=rule, learning_rate=0.01, actor_learning_rate=0.5)
        (layer,) = [m for m in model.actor.mu if isinstance(m, th.nn.Linear)]
        with th.no_grad():
            layer.weight.mul_(0.1)
            layer.bias.fill_(float(np.log(start_sum / 3)))  # Σ f(y) = e^b Σ e^(W s) ≈ start_sum
        return model

    def distance_to_one(model):
        with th.no_grad():
            return abs(float(model.actor.f(model.actor.outputs(tensor(S))).sum()) - 1)

    normalized, plain = prepared("normalized"), prepared("gradient")
    distances = [distance_to_one(normalized)]
    start = distances[0]
    for _ in range(10):
        feed(normalized, S, A, 0.0, S_NEXT)
        normalized.train(1, 1)
        distances.append(distance_to_one(normalized))
    assert all(later < earlier for earlier, later in zip(distances, distances[1:], strict=False))
    # The gradient rule (eq. 3.6) has no such pull: after the same steps Σ f(y) has hardly moved.
    for _ in range(10):
        feed(plain, S, A, 0.0, S_NEXT)
        plain.train(1, 1)
    assert start - distances[-1] > 5 * abs(start - distance_to_one(plain))


def test_no_actor_update_leaves_the_actor_unchanged():
    model = linear_model(actor_update_probability=0.0)
    before = snapshot(model.actor)
    feed(model, S, A, 1.0, S_NEXT)
    model.train(1, 1)
    for old, new in zip(before.parameters(), model.actor.parameters(), strict=True):
        assert th.equal(old, new)


def test_eq_3_7_normalises_each_action_dimension_on_its_own():
    # Two action dimensions (the tracking task): each dimension's scaled targets sum to 1 on their own.
    model = online_model(InterpolatingActors, env_id="ThesisTracking-v0", policy_kwargs={"interpolation_points": 4})
    observations = th.as_tensor(np.random.default_rng(0).uniform(-1, 1, (3, 4)), dtype=th.float32)
    f_y = model.actor.f(model.actor.outputs(observations))
    assert f_y.shape == (3, 2, 4)
    scaled = model._scaled_targets(observations, f_y)
    th.testing.assert_close(scaled.sum(dim=2), th.ones(3, 2))
    # and each equals target_j / Σ_k target_k within its dimension, target_j = f(y_j) + ∂Q/∂f(y_j)
    weights = f_y.detach().requires_grad_(True)
    (dq_df,) = th.autograd.grad(model.critic(observations, model.actor.interpolate(weights)).sum(), weights)
    targets = (f_y.detach() + dq_df).clamp_min(model.min_target)
    th.testing.assert_close(scaled, targets / targets.sum(dim=2, keepdim=True))
