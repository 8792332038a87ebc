"""Helpers for the tests: build a model and feed it one chosen transition (the learning rules); fake models on
a fake clock (the compute axis)."""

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
    """Put one transition where thesis mode's ``train`` takes it from; with rows (a list of observations,
    of actions, of rewards, ...), one transition per env, as n envs give it."""
    model._online_transition = (
        np.atleast_2d(np.asarray(obs, dtype=np.float32)),
        np.atleast_2d(np.asarray(action, dtype=np.float32)),
        np.atleast_1d(np.asarray(reward, dtype=np.float32)),
        np.atleast_2d(np.asarray(next_obs, dtype=np.float32)),
        np.atleast_1d(np.asarray(terminal, dtype=np.float32)),
    )


def parameters(module):
    return [p.detach().clone() for p in module.parameters()]


def snapshot(module):
    return copy.deepcopy(module)


def tensor(values):
    return th.as_tensor(np.asarray(values, dtype=np.float32)).reshape(1, -1)


def replay_model(algorithm, transitions, learning_rate=0.05, **kwargs):
    """A replay-mode model with plain SGD (so one step is θ - α ∇loss exactly) whose buffer holds
    ``transitions``: (obs, action, reward, next_obs, done) tuples; minibatches sample only these."""
    from stable_baselines3.common.logger import configure

    policy_kwargs = {"optimizer_class": th.optim.SGD, **kwargs.pop("policy_kwargs", {})}
    kwargs.setdefault("n_steps", 1)  # one-step targets unless a test asks (ADHDP's default is 3)
    model = algorithm(
        "MlpPolicy",
        kwargs.pop("env", "ThesisCartPole-v0"),
        learning_rate=learning_rate,
        buffer_size=len(transitions),
        learning_starts=0,
        seed=0,
        policy_kwargs=policy_kwargs,
        **kwargs,
    )
    model.set_logger(configure(None, []))
    for obs, action, reward, next_obs, done in transitions:
        model.replay_buffer.add(
            np.asarray([obs], dtype=np.float32),
            np.asarray([next_obs], dtype=np.float32),
            np.asarray([action], dtype=np.float32),
            np.asarray([reward]),
            np.asarray([done]),
            [{}],
        )
    return model


def discount_samples(model, discount):
    """Make every minibatch of ``model`` carry ``discount`` as its samples' own discount (what an n-step
    sample holds: γ^k for the k rewards it summed), so a test can tell it from ``model.gamma``."""
    sample = model._sample_replay
    model._sample_replay = lambda batch_size: sample(batch_size)._replace(
        discounts=th.full((batch_size, 1), float(discount))
    )


def shift_parameters(module, amount):
    """Add N(0, amount²) noise to every parameter of ``module`` (to make a target network differ from its source)."""
    generator = th.Generator().manual_seed(7)
    with th.no_grad():
        for parameter in module.parameters():
            parameter.add_(amount * th.randn(parameter.shape, generator=generator))


def output_layer(module):
    """The last linear layer of a network."""
    return [m for m in module.modules() if isinstance(m, th.nn.Linear)][-1]


def assert_polyak_step(model, pairs, tau):
    """Train ``model`` one gradient step and check θ' ← (1 - τ) θ' + τ θ for each (network, target) of ``pairs``
    (the targets first moved away from their networks, so that the step shows)."""
    for _, target in pairs:
        shift_parameters(target, 0.3)
    before = [snapshot(target) for _, target in pairs]
    model.train(gradient_steps=1, batch_size=4)
    for old_target, (network, target) in zip(before, pairs, strict=True):
        for old, new, moved in zip(old_target.parameters(), network.parameters(), target.parameters(), strict=True):
            th.testing.assert_close(moved, (1 - tau) * old + tau * new)


class Clock:
    """A process clock the fake models advance by exactly their work."""

    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


class FakeModel:
    """Costs ``cost`` clock-seconds a step in each round's ``learn`` (``slowdown`` times that in ``slow_rounds``)."""

    def __init__(self, clock, cost, learning_starts=0, fail_at_call=None, slow_calls=(), slowdown=1.0):
        self.clock, self.cost, self.learning_starts = clock, cost, learning_starts
        self.calls, self.fail_at_call, self.slow_calls, self.slowdown = 0, fail_at_call, slow_calls, slowdown
        self.warm_up = None
        self.env = type("Env", (), {"close": lambda self: None})()

    def learn(self, steps, reset_num_timesteps=True, callback=None):
        self.calls += 1
        if self.calls == 1:
            self.warm_up = steps
            return
        if self.calls == self.fail_at_call:
            raise FloatingPointError("non-finite action")
        self.clock.now += steps * self.cost * (self.slowdown if self.calls in self.slow_calls else 1.0)
