"""rl-zoo3: the entry point trains, tunes, enjoys and records from the shipped files; the zoo and
the harness build the same model; bad input stops before training with a clear message."""

import argparse
import os
from dataclasses import replace
from pathlib import Path

import numpy as np
import optuna
import pytest
import torch as th
import yaml

from benchmarks import harness
from benchmarks.configs import SUITES, THESIS_METHODS, build_grid
from sb3_contcontrol import ADHDP, CAI, DelayedActorUpdates, InterpolatingActors, WireFitting
from sb3_contcontrol.zoo import ALGORITHMS, THESIS_ALGOS, build_model, register
from sb3_contcontrol.zoo.__main__ import main
from sb3_contcontrol.zoo.config import HYPERPARAMS, MODES, config_file, load_yaml
from sb3_contcontrol.zoo.hyperparams_opt import convert_params, sampler, shipped_params


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def zoo(*argv):
    main([str(arg) for arg in argv])


# ---- names ---------------------------------------------------------------------------------


def test_the_seven_names_map_to_their_classes_and_files():
    assert THESIS_ALGOS == ("wf", "adhdp", "adhdp-delayed", "ia", "ia-delayed", "cai", "cai-var")
    classes = {"wf": WireFitting, "adhdp": ADHDP, "ia": InterpolatingActors, "cai": CAI}
    for algo in THESIS_ALGOS:
        assert ALGORITHMS[algo] is classes[algo.split("-")[0]]
        for mode in MODES:
            assert config_file(algo, mode).is_file()
    assert sorted(THESIS_METHODS.values()) == sorted(THESIS_ALGOS)  # the harness's names are the zoo's


def test_each_variant_is_its_line_in_a_file_of_its_own():
    # Untuned, a variant's entry is its base's plus one line; tuned, its values are its own study's.
    for mode in MODES:
        for algo, line, value in (
            ("adhdp-delayed", "actor_update_probability", "delayed"),
            ("ia-delayed", "actor_update_probability", "delayed"),
            ("cai-var", "variance", True),
        ):
            base, variant = load_yaml(config_file(algo.split("-")[0], mode)), load_yaml(config_file(algo, mode))
            assert list(variant) == list(base)
            for env_id, entry in variant.items():
                assert entry[line] == value and line not in base[env_id]
                model, _ = build_model(algo, env_id, config_file(algo, mode))
                assert (model.actor_update_probability == 1.0) == (line != "actor_update_probability")
                assert getattr(model, "variance", False) == (line == "variance")
                model.env.close()


def test_delayed_is_accepted_wherever_a_probability_is():
    model, _ = build_model("adhdp-delayed", "ThesisTracking-v0")
    assert isinstance(model.actor_update_probability, DelayedActorUpdates)
    model = ADHDP("MlpPolicy", "ThesisTracking-v0", actor_update_probability="delayed")
    assert isinstance(model.actor_update_probability, DelayedActorUpdates)
    assert model.actor_update_schedule(1.0) == pytest.approx(0.0) and model.actor_update_schedule(0.0) > 0.98
    with pytest.raises(ValueError, match="actor_update_probability.*'delayed'"):
        ADHDP("MlpPolicy", "ThesisTracking-v0", actor_update_probability="later")


# ---- train, enjoy, record_video ------------------------------------------------------------


def test_train_writes_the_zoo_log_folder_from_the_shipped_file(in_tmp):
    zoo("train", "--algo", "cai", "--env", "ThesisCartPole-v0", "-n", 400, "--eval-freq", 200, "--eval-episodes", 1,
        "--seed", 0, "-f", "logs", "-tb", "tb")  # fmt: skip
    run = in_tmp / "logs" / "cai" / "ThesisCartPole-v0_1"
    assert (run / "ThesisCartPole-v0.zip").is_file()
    evaluations = np.load(run / "evaluations.npz")
    assert list(evaluations["timesteps"]) == [200, 400]
    # Evaluated on the file's env_kwargs (the survival reward, +1 a step), not the default failure signal.
    assert evaluations["results"].min() >= 1 and np.array_equal(evaluations["results"], evaluations["ep_lengths"])
    config = dict(yaml.unsafe_load((run / "ThesisCartPole-v0" / "config.yml").read_text()))
    shipped = load_yaml(config_file("cai"))["ThesisCartPole-v0"]
    assert {key: config[key] for key in shipped} == shipped  # thesis mode, no --conf-file needed
    assert any((in_tmp / "tb" / "ThesisCartPole-v0").iterdir())

    model = CAI.load(run / "ThesisCartPole-v0.zip")
    assert model.online and model.num_timesteps == 400

    zoo("enjoy", "--algo", "cai", "--env", "ThesisCartPole-v0", "-n", 300, "--no-render")  # logs/ by default
    zoo("record_video", "--algo", "cai", "--env", "ThesisCartPole-v0", "-f", "logs", "-n", 50)
    videos = list((run / "videos").glob("*.mp4"))
    assert videos and videos[0].stat().st_size > 1000


@pytest.mark.parametrize("script", ["train", "enjoy"])
def test_the_zoo_trains_and_enjoys_with_one_torch_thread_unless_told(in_tmp, monkeypatch, script):
    # rl-zoo3 leaves torch at one thread per core unless --num-threads is given; on the CPU the front
    # gives one, as the harness does, and a thread count the user passes is kept.
    seen = []
    zoo("train", "--algo", "cai", "--env", "ThesisCartPole-v0", "-n", 100, "--eval-freq", -1)
    monkeypatch.setattr(th, "set_num_threads", lambda n: seen.append(n))
    monkeypatch.setattr(th.cuda, "is_available", lambda: False)
    run = [script, "--algo", "cai", "--env", "ThesisCartPole-v0", "-n", 100]
    run += ["--eval-freq", -1] if script == "train" else ["--no-render"]
    zoo(*run)
    zoo(*run, "--num-threads", 2)
    assert seen == [1, 2]


def test_mode_replay_and_params_select_what_is_trained(in_tmp):
    zoo("train", "--algo", "adhdp", "--env", "ThesisTracking-v0", "--mode", "replay", "-n", 300, "--eval-freq", -1,
        "-params", "learning_starts:100", "actor_update_probability:'delayed'",
        "actor_learning_rate:'lin_0.0005'")  # fmt: skip
    model = ADHDP.load(in_tmp / "logs" / "adhdp" / "ThesisTracking-v0_1" / "ThesisTracking-v0.zip")
    assert not model.online and model.learning_starts == 100 and model.tau == 0.01656  # replay/adhdp.yml
    assert isinstance(model.actor_update_probability, DelayedActorUpdates)


def test_a_tiny_study_tunes_and_its_trial_trains(in_tmp):
    storage = in_tmp / "study.log"
    zoo(
        "train",
        "--algo",
        "ia",
        "--env",
        "ThesisTracking-v0",
        "-optimize",
        "--n-trials",
        2,
        "-n",
        300,
        "--n-evaluations",
        2,
        "--eval-episodes",
        1,
        "--seed",
        100,
        "--storage",
        storage,
        "--study-name",
        "tiny",
    )
    # Without --no-optim-plots: the zoo's plots need plotly, which is not installed; the study must not crash.
    study = optuna.load_study(
        study_name="tiny",
        storage=optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(storage))),
    )
    assert len(study.trials) == 2
    assert {"learning_rate", "actor_rate_ratio", "interpolation_points", "actor_rule", "reward_scale"} <= set(
        study.trials[0].params
    )
    assert list((in_tmp / "logs" / "ia").glob("report_ThesisTracking-v0_*.csv"))  # the zoo's report
    for trial_id, number in (("0", 0), ("best", study.best_trial.number)):  # the zoo itself skips trial 0
        # fmt: off
        zoo("train", "--algo", "ia", "--env", "ThesisTracking-v0", "-n", 200, "--eval-freq", -1, "--seed", 100,
            "--storage", storage, "--study-name", "tiny", "--trial-id", trial_id, "-params", "learning_starts:5")
        # fmt: on
        saved = max((in_tmp / "logs" / "ia").glob("ThesisTracking-v0_*/ThesisTracking-v0.zip"), key=os.path.getmtime)
        model = InterpolatingActors.load(saved)
        assert model.gamma == pytest.approx(1 - study.trials[number].params["one_minus_gamma"])
        assert model.reward_scale == pytest.approx(study.trials[number].params["reward_scale"])
        assert model.learning_starts == 5  # the command's -params still apply


@pytest.mark.parametrize("mode, replay_space", [("replay", True), ("thesis", False)])
def test_a_study_searches_its_modes_space(in_tmp, mode, replay_space):
    """The trials of a study on a mode's file draw from that mode's ranges: Adam's learning rates,
    minibatch sizes and τ in replay mode (building the model once must not put thesis mode's back)."""
    storage = in_tmp / "study.log"
    zoo("train", "--algo", "cai", "--env", "ThesisTracking-v0", "--mode", mode, "-optimize", "--n-trials", 1,
        "-n", 200, "--n-evaluations", 1, "--eval-episodes", 1, "--seed", 100, "--storage", storage,
        "--study-name", "space", "--no-optim-plots", "-params", "learning_starts:50")  # fmt: skip
    study = optuna.load_study(
        study_name="space",
        storage=optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(storage))),
    )
    trial = study.trials[0]
    assert ({"batch_size_pow", "tau"} <= set(trial.params)) == replay_space
    assert trial.distributions["learning_rate"].high == (3e-3 if replay_space else 0.1)


@pytest.mark.parametrize("algo", THESIS_ALGOS)
@pytest.mark.parametrize("online, exploration", [(True, "gaussian"), (False, "epsilon_greedy")])
def test_samplers_give_keywords_the_algorithm_takes(algo, online, exploration):
    trial = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=1)).ask()
    sampled = sampler(algo, online, exploration)(trial, 1, 1, {})
    assert convert_params(trial.params) == sampled  # what --trial-id rebuilds
    if algo != "wf":
        assert sampled["actor_learning_rate"] != sampled["learning_rate"] or trial.params["actor_rate_ratio"] == 1
    mode = "thesis" if online else "replay"
    model, _ = build_model(
        algo, "ThesisTracking-v0", config_file(algo, mode), hyperparams={**sampled, "exploration": exploration}
    )
    model.learn(20)


THESIS_TASKS = ("ThesisTracking-v0", "ThesisTrackingObstacle-v0", "ThesisCartPole-v0")


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("algo", THESIS_ALGOS)
def test_a_warm_start_trial_trains_exactly_the_shipped_file(algo, mode):
    """benchmarks.tune queues the shipped settings as a study's trial: converted back, those raw
    values must build the model the file alone builds (same parameters after training)."""
    path = config_file(algo, mode)
    accepted = 0
    for env_id in THESIS_TASKS:
        try:
            params = shipped_params(load_yaml(path)[env_id], algo, online=mode == "thesis")
        except ValueError:
            continue  # e.g. β constant under a decaying α: the search space cannot express it
        accepted += 1
        hyperparams = {**convert_params(params), "learning_starts": 50}
        trained = []
        for overrides in ({"learning_starts": 50}, hyperparams):  # each built (seeded) and trained in turn
            model, _ = build_model(algo, env_id, path, seed=4, hyperparams=overrides, n_timesteps=150)
            trained.append(list(model.learn(150).policy.parameters()))
        for a, b in zip(*trained, strict=True):
            assert th.equal(a, b), (env_id, params)
    assert accepted >= 1


def test_a_warm_start_refuses_what_a_trial_would_change():
    entry = {"learning_rate": "lin_0.03", "actor_learning_rate": 0.001, "gamma": 0.9, "exploration_std": 0.1}
    with pytest.raises(ValueError, match="actor_learning_rate"):
        shipped_params(entry, "cai")
    with pytest.raises(ValueError, match="activation_fn"):
        elu = {**entry, "actor_learning_rate": None, "policy_kwargs": "dict(net_arch=[64], activation_fn=nn.ELU)"}
        shipped_params(elu, "cai")


def test_a_warm_start_keeps_the_files_hidden_units():
    from torch import nn

    entry = {"learning_rate": 0.03, "gamma": 0.9, "exploration_std": 0.1, "policy_kwargs": "dict(net_arch=[64])"}
    relu = {**entry, "policy_kwargs": "dict(net_arch=[64], activation_fn=nn.ReLU)"}
    assert shipped_params(relu, "cai")["activation_fn"] == "relu"
    assert shipped_params(entry, "cai")["activation_fn"] == "tanh"  # the policy's default
    assert convert_params(shipped_params(relu, "cai"))["policy_kwargs"]["activation_fn"] is nn.ReLU
    replay = {**entry, "online": False, "batch_size": 64, "tau": 0.005, "policy_kwargs": "dict(net_arch=[64, 64])"}
    assert shipped_params(replay, "adhdp", online=False)["activation_fn"] == "relu"  # ADHDP's replay-mode units
    assert shipped_params(replay, "cai", online=False)["activation_fn"] == "tanh"


def test_the_space_decays_sigma_linearly_and_a_trial_from_before_keeps_it_constant():
    entry = {"learning_rate": 0.03, "gamma": 0.9, "exploration_std": "lin_0.8", "policy_kwargs": "dict(net_arch=[64])"}
    params = shipped_params(entry, "cai")
    assert (params["exploration_std"], params["exploration_schedule"]) == (0.8, "linear")
    assert convert_params(params)["exploration_std"] == "lin_0.8"
    assert shipped_params({**entry, "exploration_std": 0.3}, "cai")["exploration_schedule"] == "constant"
    assert convert_params({**params, "exploration_schedule": "constant"})["exploration_std"] == 0.8
    before = {k: v for k, v in params.items() if k != "exploration_schedule"}  # a trial of the older space
    assert convert_params(before)["exploration_std"] == 0.8
    assert "exploration_schedule" not in shipped_params(entry, "cai", exploration="epsilon_greedy")


def test_a_warm_start_keeps_cais_target_action():
    entry = {"learning_rate": 0.03, "gamma": 0.9, "exploration_std": 0.1, "policy_kwargs": "dict(net_arch=[64])"}
    assert shipped_params({**entry, "improve_toward": "sampled"}, "cai")["improve_toward"] == "sampled"
    assert shipped_params(entry, "cai-var")["improve_toward"] == "executed"  # the constructor's default
    assert convert_params(shipped_params({**entry, "improve_toward": "sampled"}, "cai"))["improve_toward"] == "sampled"
    assert "improve_toward" not in shipped_params(entry, "adhdp")  # CAI's own


def test_the_space_sizes_cais_critic_apart_and_a_trial_from_before_keeps_one_size():
    entry = {"learning_rate": 0.03, "gamma": 0.9, "exploration_std": 0.1}
    split = {**entry, "policy_kwargs": "dict(net_arch=dict(pi=[64, 64], vf=[128, 128]))"}
    params = shipped_params(split, "cai")
    assert (params["net_arch"], params["critic_net_arch"]) == ("64x64", "128x128")
    assert convert_params(params)["policy_kwargs"]["net_arch"] == {"pi": [64, 64], "vf": [128, 128]}
    same = shipped_params({**entry, "policy_kwargs": "dict(net_arch=[64])"}, "cai-var")
    assert (same["net_arch"], same["critic_net_arch"]) == ("64", "64")
    assert convert_params(same)["policy_kwargs"]["net_arch"] == [64]  # one size: a list, as the file writes it
    before = {k: v for k, v in same.items() if k != "critic_net_arch"}  # a trial of the older space
    assert convert_params({**before, "net_arch": "128"})["policy_kwargs"]["net_arch"] == [128]
    assert "critic_net_arch" not in shipped_params({**entry, "policy_kwargs": "dict(net_arch=[64])"}, "adhdp")
    with pytest.raises(ValueError, match="CAI only"):
        shipped_params({**entry, "policy_kwargs": "dict(net_arch=dict(pi=[64], qf=[64]))"}, "adhdp")
    with pytest.raises(ValueError, match="critic_net_arch"):
        shipped_params({**entry, "policy_kwargs": "dict(net_arch=dict(pi=[64], vf=[96]))"}, "cai")
    trial = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=0)).ask()
    sampler("cai", True)(trial, 1, 1, {})
    assert trial.distributions["critic_net_arch"].choices == (*trial.distributions["net_arch"].choices, "128x128")


# ---- one source of truth --------------------------------------------------------------------


def shipped_entries():
    for path in sorted(HYPERPARAMS.glob("*/*.yml")):
        for env_id in load_yaml(path):
            yield pytest.param(path, env_id, id=f"{path.parent.name}/{path.stem}/{env_id}")


def zoo_model(algo, env_id, path, overrides, log_folder):
    """What ``rl_zoo3.train`` builds: ExperimentManager.setup_experiment, as its train() calls it."""
    from rl_zoo3.exp_manager import ExperimentManager

    manager = ExperimentManager(
        argparse.Namespace(), algo, env_id, str(log_folder), n_timesteps=500, eval_freq=-1,
        hyperparams=overrides, seed=3, verbose=0, config=str(path),
    )  # fmt: skip
    model, _ = manager.setup_experiment()
    return model


@pytest.mark.parametrize("path, env_id", list(shipped_entries()))
def test_zoo_and_harness_build_the_same_model(path, env_id, tmp_path):
    mode, algo = path.parent.name, path.stem
    method = next(name for name, zoo_name in {**THESIS_METHODS, "DDPG": "ddpg", "TD3": "td3", "TQC": "tqc"}.items()
                  if zoo_name == algo)  # fmt: skip
    suite = "full" if env_id in SUITES["full"].tasks else "standard"  # the standard suite's other tasks
    (spec,) = [
        spec
        for spec in build_grid(suite, seeds=1, methods=[method], tasks=[env_id], steps=500)
        if spec.exploration in (None, "gaussian") and spec.mode in (None, mode)
    ]
    # Replay mode: learn within the 500 steps, so the updates are compared and not only the start.
    overrides = {"learning_starts": 250} if spec.hyperparams.get("learning_starts", 0) > 250 else {}
    if spec.exploration is not None:
        overrides["exploration"] = spec.exploration
    # Each side is built (which seeds every generator with 3) and trained before the other is built.
    zoo_side = zoo_model(algo, env_id, path, overrides, tmp_path / "logs").learn(500)
    harness_side = harness.make_model(replace(spec, seed=3, hyperparams={**spec.hyperparams, **overrides})).learn(500)
    assert type(zoo_side) is type(harness_side)
    zoo_parameters = list(zoo_side.policy.state_dict().items())
    harness_parameters = list(harness_side.policy.state_dict().items())
    assert [name for name, _ in zoo_parameters] == [name for name, _ in harness_parameters]
    for (name, a), (_, b) in zip(zoo_parameters, harness_parameters, strict=True):
        assert th.equal(a, b), name
    assert zoo_side.num_timesteps == harness_side.num_timesteps == 500


def test_lin_schedule_on_the_actor_rate_is_supported_by_both(tmp_path):
    overrides = {"actor_learning_rate": "lin_0.002"}
    zoo_side = zoo_model("cai", "ThesisTracking-v0", config_file("cai"), overrides, tmp_path)
    harness_side, _ = build_model("cai", "ThesisTracking-v0", hyperparams=overrides)
    for model in (zoo_side, harness_side):
        assert model.actor_lr_schedule(1.0) == pytest.approx(0.002) and model.actor_lr_schedule(0.25) == pytest.approx(
            0.0005
        )


# ---- bad input -----------------------------------------------------------------------------


def test_unknown_algo_exits_and_lists_the_seven_names(in_tmp, capsys):
    with pytest.raises(SystemExit) as exit_:
        zoo("train", "--algo", "cacla", "--env", "ThesisCartPole-v0")
    assert exit_.value.code == 2
    message = capsys.readouterr().err
    assert "cacla" in message and all(name in message for name in THESIS_ALGOS)


@pytest.mark.parametrize(
    "params, words",
    [
        (["gamma:2.0"], ["cai.yml", "ThesisCartPole-v0", "gamma"]),
        (["exploration_stdd:0.1"], ["cai.yml", "ThesisCartPole-v0", "exploration_stdd"]),
        (["learning_rate:'exp_0.1'"], ["cai.yml", "ThesisCartPole-v0", "learning_rate"]),
        (["policy_kwargs:'dict(net_arch=[64], activation_fn=nn.Nope)'"], ["cai.yml", "policy_kwargs", "nn.Nope"]),
    ],
)
def test_a_rejected_key_exits_2_before_training(in_tmp, capsys, params, words):
    with pytest.raises(SystemExit) as exit_:
        zoo("train", "--algo", "cai", "--env", "ThesisCartPole-v0", "-params", *params)
    assert exit_.value.code == 2
    message = capsys.readouterr().err
    assert all(word in message for word in words), message
    assert not (in_tmp / "logs").exists()  # nothing was started


def test_a_malformed_file_exits_2_naming_it(in_tmp, capsys):
    bad = in_tmp / "bad.yml"
    bad.write_text("ThesisCartPole-v0:\n  gamma: [0.9\n")
    missing = in_tmp / "other.yml"
    missing.write_text("ThesisTracking-v0:\n  policy: MlpPolicy\n  n_timesteps: 10\n")
    for path, words in ((bad, ["bad.yml", "malformed"]), (missing, ["other.yml", "ThesisCartPole-v0"])):
        with pytest.raises(SystemExit) as exit_:
            zoo("train", "--algo", "cai", "--env", "ThesisCartPole-v0", "--conf-file", path)
        assert exit_.value.code == 2
        message = capsys.readouterr().err
        assert all(word in message for word in words), message
    assert not (in_tmp / "logs").exists()


def test_mode_and_conf_file_together_are_refused(in_tmp, capsys):
    with pytest.raises(SystemExit) as exit_:
        zoo("train", "--algo", "cai", "--env", "ThesisCartPole-v0", "--mode", "replay", "--conf-file", "x.yml")
    assert exit_.value.code == 2 and "--mode" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        zoo("train", "--algo", "cai", "--env", "ThesisCartPole-v0", "--mode", "online")


def test_register_is_idempotent_and_adds_to_the_zoos_tables():
    from rl_zoo3 import hyperparams_opt
    from rl_zoo3.utils import ALGOS

    register()
    register(online=False)
    assert all(ALGOS[name] is ALGORITHMS[name] for name in THESIS_ALGOS)
    assert set(THESIS_ALGOS) <= set(hyperparams_opt.HYPERPARAMS_SAMPLER) & set(hyperparams_opt.HYPERPARAMS_CONVERTER)
    assert "td3" in ALGOS and Path(config_file("td3")).parent.name == "baselines"


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("algo", ["ia", "ia-delayed"])
def test_every_interpolating_actors_entry_names_its_actor_rule(algo, mode):
    """The class's default rule (eq. 3.6) is not the thesis's (eq. 3.7): a shipped entry says which it uses,
    so that a change of the default cannot change what a tuned or measured file learns."""
    for task, entry in load_yaml(config_file(algo, mode)).items():
        assert entry.get("actor_rule") in ("normalized", "gradient"), (algo, mode, task)
    assert InterpolatingActors("MlpPolicy", "ThesisTracking-v0").actor_rule == "gradient"


def test_a_trial_that_diverges_is_pruned_and_the_study_goes_on(in_tmp, monkeypatch):
    """rl-zoo3's objective prunes a trial that raises ValueError (what a NaN action raised in the env before
    the learners checked it); a DivergenceError must be one, or the whole study stops at the first."""
    import sb3_contcontrol.common.off_policy as off_policy

    finite, calls = off_policy.all_finite, []

    def first_trial_diverges(values):  # the first trial's first action is "not finite"
        calls.append(1)
        return len(calls) > 1 and finite(values)

    monkeypatch.setattr(off_policy, "all_finite", first_trial_diverges)
    storage = in_tmp / "study.log"
    zoo("train", "--algo", "wf", "--env", "ThesisTracking-v0", "-optimize", "--n-trials", 2, "-n", 100,
        "--n-evaluations", 1, "--eval-episodes", 1, "--seed", 100, "--storage", storage,
        "--study-name", "diverging", "--no-optim-plots")  # fmt: skip
    study = optuna.load_study(
        study_name="diverging",
        storage=optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(storage))),
    )
    assert [trial.state.name for trial in study.trials] == ["PRUNED", "COMPLETE"]


def test_a_study_continued_in_a_new_run_draws_new_points(in_tmp):
    """The zoo seeds a study's sampler from --seed: started again on its journal, a study among its random start
    trials would draw its first points again. Continued, its sampler is seeded from the seed and the trial
    count; a new study keeps the seed as given."""
    from sb3_contcontrol.zoo.__main__ import continued_seed, trials_so_far

    storage = in_tmp / "study.log"
    assert trials_so_far(str(storage), "continued") == 0 and continued_seed(100, 0) == 100
    for _ in range(2):  # two runs of one trial each, as a study stopped and started again
        zoo("train", "--algo", "wf", "--env", "ThesisTracking-v0", "-optimize", "--n-trials", 1, "-n", 100,
            "--n-evaluations", 1, "--eval-episodes", 1, "--seed", 100, "--storage", storage,
            "--study-name", "continued", "--no-optim-plots")  # fmt: skip
    study = optuna.load_study(
        study_name="continued",
        storage=optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(storage))),
    )
    first, second = study.trials
    assert trials_so_far(str(storage), "continued") == 2
    assert first.params.keys() == second.params.keys() and first.params != second.params
    assert continued_seed(100, 1) != 100 and continued_seed(100, 1) != continued_seed(100, 2)


def test_max_batch_size_caps_the_minibatch_a_study_draws(in_tmp):
    """rl-zoo3's TD3 space draws minibatches up to 2^11; with --max-batch-size 300 the study's distribution of
    batch_size_pow stops at 8 (256, the power of two below), in the journal as in every trial."""
    storage = in_tmp / "study.log"
    baselines = HYPERPARAMS / "baselines" / "td3.yml"
    zoo("train", "--algo", "td3", "--env", "ThesisTracking-v0", "--conf-file", baselines, "-optimize",
        "--max-batch-size", 300, "--n-trials", 3, "--sampler", "random", "-n", 100, "--n-evaluations", 1,
        "--eval-episodes", 1, "--seed", 100, "--storage", storage, "--study-name", "capped",
        "--no-optim-plots")  # fmt: skip
    study = optuna.load_study(
        study_name="capped",
        storage=optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(storage))),
    )
    assert len(study.trials) == 3
    for trial in study.trials:
        assert trial.distributions["batch_size_pow"].high == 8 and 2 <= trial.params["batch_size_pow"] <= 8


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--algo", "td3", "--max-batch-size", "many"], "--max-batch-size many: expected a whole number"),
        (["--algo", "td3", "--max-batch-size", "0"], "--max-batch-size 0: expected a whole number"),
        (["--algo", "td3", "--max-batch-size", "2"], "--max-batch-size 2: the sampler's smallest minibatch is 4"),
        (["--algo", "cai", "--mode", "replay", "--max-batch-size", "16"], "smallest minibatch is 32"),
        (["--algo", "cai", "--max-batch-size", "256"], "the sampler of --algo cai draws no minibatch"),
    ],
)
def test_a_bad_max_batch_size_stops_before_the_study(in_tmp, capsys, argv, message):
    with pytest.raises(SystemExit):
        zoo("train", *argv, "--env", "ThesisTracking-v0", "-optimize", "-n", 100)
    assert message in capsys.readouterr().err
    assert not (in_tmp / "logs").exists()


def test_max_batch_size_needs_optimize(in_tmp, capsys):
    with pytest.raises(SystemExit):
        zoo("train", "--algo", "td3", "--env", "ThesisTracking-v0", "--max-batch-size", 256, "-n", 100)
    assert "--max-batch-size caps what -optimize samples" in capsys.readouterr().err


def test_a_study_keeps_the_files_policy_kwargs_that_its_space_does_not_search(in_tmp):
    """ADHDP's space searches the hidden layers and units, not the actor's output: a file's linear output
    stays in every trial and in a model trained from a trial, while the sampled layers replace the file's."""
    fixed = {"actor_output": "linear", "net_arch": [8]}
    trial = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=1)).ask()
    sampled = sampler("adhdp", True, "gaussian", fixed)(trial, 1, 1, {})
    assert sampled["policy_kwargs"]["actor_output"] == "linear" and sampled["policy_kwargs"]["net_arch"] != [8]
    assert convert_params(trial.params, fixed) == sampled
    assert "actor_output" not in convert_params(trial.params)["policy_kwargs"]  # rl-zoo3's way: replaced whole

    as_ran = Path(harness.__file__).parent / "hyperparams" / "as-ran" / "thesis" / "adhdp.yml"
    storage = in_tmp / "study.log"
    common = ["--algo", "adhdp", "--env", "ThesisTracking-v0", "--conf-file", as_ran, "--seed", 100]
    common += ["--storage", storage, "--study-name", "linear"]
    zoo("train", *common, "-optimize", "--n-trials", 1, "-n", 100, "--n-evaluations", 1, "--eval-episodes", 1,
        "--no-optim-plots")  # fmt: skip
    from rl_zoo3 import hyperparams_opt

    assert hyperparams_opt.HYPERPARAMS_SAMPLER["adhdp"].keywords["policy_kwargs"]["actor_output"] == "linear"
    register()  # as a new process starts: the converter that --trial-id uses knows no file
    zoo("train", *common, "-n", 100, "--eval-freq", -1, "--trial-id", "0")
    saved = next((in_tmp / "logs" / "adhdp").glob("ThesisTracking-v0_*/ThesisTracking-v0.zip"))
    model = ADHDP.load(saved)
    assert model.policy_kwargs["actor_output"] == "linear"
    assert not isinstance(model.policy.actor.mu[-1], th.nn.Tanh)
    register()  # the default samplers back, for the tests after this one
