"""What each method writes to TensorBoard besides SB3's own metrics."""

import pytest
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from sb3_contcontrol import ADHDP, CAI, DelayedActorUpdates, InterpolatingActors, WireFitting


def logged_tags(log_dir):
    (run,) = [p for p in log_dir.iterdir() if p.is_dir()]
    accumulator = EventAccumulator(str(run))
    accumulator.Reload()
    return set(accumulator.Tags()["scalars"])


@pytest.mark.parametrize("mode", ["thesis", "replay"])
@pytest.mark.parametrize(
    "algorithm, kwargs, expected",
    [
        (
            CAI,
            {"variance": True, "exploration": "epsilon_greedy"},
            {"train/td_error_variance", "rollout/exploration_rate"},
        ),
        (CAI, {"exploration": "gaussian"}, {"rollout/exploration_std"}),
        (ADHDP, {"actor_update_probability": DelayedActorUpdates()}, {"rollout/exploration_std"}),
        (
            InterpolatingActors,
            {"actor_update_probability": DelayedActorUpdates(), "exploration": "epsilon_greedy"},
            {"train/weight_entropy", "train/sum_f_y", "rollout/exploration_rate"},
        ),
        (InterpolatingActors, {"actor_rule": "gradient"}, {"train/weight_entropy", "train/sum_f_y"}),
    ],
)
def test_tensorboard_metrics(tmp_path, mode, algorithm, kwargs, expected):
    settings = {**algorithm.presets[mode], **kwargs}
    if mode == "replay":
        settings.update(learning_starts=20, batch_size=16)
    model = algorithm("MlpPolicy", "ThesisCartPole-v0", tensorboard_log=str(tmp_path), seed=0, **settings)
    model.learn(400, log_interval=1)
    tags = logged_tags(tmp_path)
    common = {
        "train/td_error",
        "train/actor_update_fraction",
        "train/actor_update_probability",
        "train/learning_rate",
        "train/actor_learning_rate",
        "rollout/ep_len_mean",
        "rollout/ep_rew_mean",
    }
    assert common | expected <= tags
    assert (tmp_path / f"{algorithm.__name__}_1").is_dir()


@pytest.mark.parametrize("mode", ["thesis", "replay"])
def test_wire_fitting_metrics(tmp_path, mode):
    settings = {**WireFitting.presets[mode], "exploration": "epsilon_greedy"}
    if mode == "replay":
        settings.update(learning_starts=20, batch_size=16)
    model = WireFitting("MlpPolicy", "ThesisCartPole-v0", tensorboard_log=str(tmp_path), seed=0, **settings)
    model.learn(400, log_interval=1)
    tags = logged_tags(tmp_path)
    expected = {
        "train/td_error",
        "train/greedy_wire",
        "train/wire_value_spread",
        "rollout/exploration_rate",
        "train/learning_rate",
    }
    assert expected <= tags
    no_actor = {"train/actor_update_fraction", "train/actor_update_probability", "train/actor_learning_rate"}
    assert not no_actor & tags  # no separate actor


def test_per_update_diagnostics_are_computed_only_when_the_logger_writes(tmp_path, monkeypatch):
    from stable_baselines3.common.logger import configure

    calls = []
    monkeypatch.setattr(InterpolatingActors, "_record_weights", lambda self, f_y: calls.append(1))
    quiet = InterpolatingActors("MlpPolicy", "ThesisTracking-v0", seed=0, **InterpolatingActors.presets["thesis"])
    quiet.learn(50)  # verbose=0 and no TensorBoard: SB3's logger has no output
    assert not quiet._log_diagnostics and calls == []
    quiet.set_logger(configure(str(tmp_path), ["csv"]))
    quiet.learn(50)
    assert quiet._log_diagnostics and len(calls) == 50
