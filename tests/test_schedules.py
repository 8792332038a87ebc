"""The thesis's exponential schedules: ε(t) = 0.01^(t/T) and the actor update probability 1 - p(t)."""

import pytest

from sb3_contcontrol import CAI, DelayedActorUpdates, ExponentialSchedule


def test_exponential_schedule_start_middle_end():
    schedule = ExponentialSchedule(1.0, 0.01)
    assert schedule(1.0) == pytest.approx(1.0)
    assert schedule(0.5) == pytest.approx(0.1)
    assert schedule(0.0) == pytest.approx(0.01)
    assert schedule(0.75) == pytest.approx(0.01**0.25)


def test_exponential_schedule_end_fraction():
    schedule = ExponentialSchedule(1.0, 0.01, end_fraction=0.5)
    assert schedule(0.75) == pytest.approx(0.1)
    assert schedule(0.5) == pytest.approx(0.01)
    assert schedule(0.1) == pytest.approx(0.01)


def test_delayed_actor_updates_probability():
    schedule = DelayedActorUpdates()
    assert schedule(1.0) == pytest.approx(0.0)
    assert schedule(0.5) == pytest.approx(0.9)
    assert schedule(0.0) == pytest.approx(0.99)


def test_epsilon_follows_the_schedule_during_learn():
    from stable_baselines3.common.callbacks import BaseCallback

    class Record(BaseCallback):
        def __init__(self):
            super().__init__()
            self.rates = {}

        def _on_step(self):
            self.rates[self.num_timesteps] = self.model.exploration_rate
            return True

    recorder = Record()
    model = CAI("MlpPolicy", "ThesisTracking-v0", **CAI.presets["thesis"], exploration="epsilon_greedy", seed=0)
    model.learn(1000, callback=recorder)
    # The callback runs before _on_step updates ε, so at step t it sees ε of step t - 1.
    assert recorder.rates[1] == pytest.approx(1.0)
    assert recorder.rates[501] == pytest.approx(0.1)
    assert model.exploration_rate == pytest.approx(0.01)


def test_actor_update_probability_follows_the_schedule_during_learn():
    model = CAI(
        "MlpPolicy",
        "ThesisTracking-v0",
        **CAI.presets["thesis"],
        actor_update_probability=DelayedActorUpdates(),
        seed=0,
    )
    model.learn(400)
    assert model.actor_update_schedule(model._current_progress_remaining) == pytest.approx(0.99)


def test_delayed_updates_update_the_actor_rarely_early_and_often_late():
    model = CAI("MlpPolicy", "ThesisTracking-v0", **CAI.presets["thesis"], seed=0)
    model.actor_update_schedule = DelayedActorUpdates()
    model.set_logger(__import__("stable_baselines3.common.logger", fromlist=["configure"]).configure(None, []))
    model._current_progress_remaining = 0.95
    early = sum(model._draw_actor_update() for _ in range(2000)) / 2000
    model._current_progress_remaining = 0.05
    late = sum(model._draw_actor_update() for _ in range(2000)) / 2000
    assert early == pytest.approx(1 - 0.01**0.05, abs=0.04)
    assert late == pytest.approx(1 - 0.01**0.95, abs=0.02)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"start": 0.0, "end": 0.01}, "start"),
        ({"start": 1.0, "end": -0.1}, "end"),
        ({"start": 1.0, "end": 0.01, "end_fraction": 0.0}, "end_fraction"),
    ],
)
def test_exponential_schedule_rejects_bad_values(kwargs, name):
    with pytest.raises(ValueError, match=name):
        ExponentialSchedule(**kwargs)


def test_delayed_actor_updates_rejects_bad_values():
    with pytest.raises(ValueError, match="final_skip"):
        DelayedActorUpdates(final_skip=1.5)


def test_rates_take_the_zoos_linear_notation():
    model = CAI("MlpPolicy", "ThesisTracking-v0", learning_rate="lin_0.01", actor_learning_rate="lin_0.002")
    assert model.lr_schedule(1.0) == pytest.approx(0.01) and model.lr_schedule(0.5) == pytest.approx(0.005)
    assert model.actor_lr_schedule(0.25) == pytest.approx(0.0005) and model.actor_lr_schedule(0.0) == 0.0
    for name, value in (("learning_rate", "exp_0.01"), ("actor_learning_rate", "lin_-1"), ("learning_rate", "lin_")):
        with pytest.raises(ValueError, match=f"{name}=.*lin_<initial value>"):
            CAI("MlpPolicy", "ThesisTracking-v0", **{name: value})


def test_exploration_std_decays_on_its_schedule_during_learn():
    # "lin_0.5": σ falls linearly from 0.5 to 0 over the run. The noise drawn at each step (the sample the
    # actor's rule keeps with improve_toward="sampled", minus the greedy action just before it) has that σ.
    import numpy as np
    import torch as th
    from stable_baselines3.common.callbacks import BaseCallback

    class Record(BaseCallback):
        def __init__(self):
            super().__init__()
            self.noise = {}

        def _on_rollout_start(self):
            self.greedy = self.model._greedy_scaled_action(th.as_tensor(self.model._last_obs)).numpy()

        def _on_step(self):
            self.noise[self.num_timesteps] = self.locals["buffer_actions"][0] - self.greedy[0]
            return True

    recorder = Record()
    settings = {**CAI.presets["thesis"], "learning_starts": 0, "improve_toward": "sampled", "seed": 0}
    model = CAI("MlpPolicy", "ThesisTracking-v0", **settings, exploration_std="lin_0.5")
    assert model.exploration_std_schedule(1.0) == pytest.approx(0.5)
    model.learn(4000, callback=recorder)
    early = np.array([recorder.noise[t] for t in range(1, 401)])
    late = np.array([recorder.noise[t] for t in range(3601, 4001)])
    # σ falling linearly from a to b over a stretch: the noise's root mean square is √((a² + ab + b²) / 3)
    rms = lambda a, b: ((a * a + a * b + b * b) / 3) ** 0.5  # noqa: E731
    assert np.sqrt(np.mean(early**2)) == pytest.approx(rms(0.5, 0.45), rel=0.06)  # the first tenth
    assert np.sqrt(np.mean(late**2)) == pytest.approx(rms(0.05, 0.0), rel=0.06)  # the last
    assert model._exploration_sigma == pytest.approx(0.0, abs=1e-6)


def test_exploration_std_takes_the_zoos_linear_notation_and_refuses_the_rest():
    assert CAI("MlpPolicy", "ThesisTracking-v0", exploration_std=0.2).exploration_std_schedule(0.1) == 0.2
    for value in ("lin_0", "exp_0.3", "lin_x", -0.1, float("nan"), True):
        with pytest.raises(ValueError, match="exploration_std="):
            CAI("MlpPolicy", "ThesisTracking-v0", exploration_std=value)
