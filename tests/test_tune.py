"""The tuning studies: journals, warm starts, validation on tuning seeds, applying a trial to a shipped file."""

import json

import pytest


def test_a_journal_kept_gzipped_is_unpacked_with_its_trials_and_packed_to_the_same_bytes(tmp_path, monkeypatch):
    from benchmarks import tune

    monkeypatch.setattr(tune, "STUDIES", tmp_path)
    path = tune.journal("thesis", "cai", "ThesisTracking-v0")
    path.parent.mkdir()
    study = tune.open_study(path, "thesis", "cai", "ThesisTracking-v0")
    study.optimize(lambda trial: trial.suggest_float("x", 0, 1), n_trials=3)
    tune.pack(path)
    copy = tune.packed(path)
    first = copy.read_bytes()
    tune.pack(path)
    assert copy.read_bytes() == first and len(first) < path.stat().st_size
    path.unlink()  # a fresh clone holds only the gzipped copy
    again = tune.journal("thesis", "cai", "ThesisTracking-v0")
    assert again == path and len(tune.open_study(again, "thesis", "cai", "ThesisTracking-v0").trials) == 3


def test_tune_commands_keep_the_study_in_its_journal(tmp_path):
    from benchmarks import tune

    command = tune.command("cai", "ThesisTracking-v0", "thesis", 24, 100_000, tmp_path)
    assert command[command.index("--storage") + 1].endswith("studies/thesis/cai__ThesisTracking-v0.log")
    assert command[command.index("--seed") + 1] == "100"  # a tuning seed, disjoint from the evaluation seeds 0-9
    assert "--max-total-trials" in command  # resumable: the trials already in the journal count
    assert tune.summary(tmp_path).count("\n") == 1  # no study there: the header only
    assert command[command.index("--pruner") + 1] == "median"
    apart = tune.command("cai", "ThesisTracking-v0", "thesis", 24, 100_000, tmp_path, "kept", "none")
    assert apart[apart.index("--storage") + 1].endswith("studies/kept/cai__ThesisTracking-v0.log")
    assert apart[apart.index("--pruner") + 1] == "none"
    assert apart[apart.index("--study-name") + 1] == "thesis__cai__ThesisTracking-v0"


def test_apply_names_a_study_kept_apart_and_the_record_in_its_one_line_mark(tmp_path, monkeypatch):
    import shutil

    import optuna

    from benchmarks import tune
    from sb3_contcontrol.zoo.config import config_file
    from sb3_contcontrol.zoo.hyperparams_opt import sampler

    monkeypatch.setattr(tune, "STUDIES", tmp_path / "studies")
    task = "ThesisTrackingObstacle-v0"
    path = tune.journal("thesis", "cai", task, "kept")
    assert path == tmp_path / "studies" / "kept" / f"cai__{task}.log"
    path.parent.mkdir(parents=True)
    storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(path)))
    study = optuna.create_study(storage=storage, study_name=f"thesis__cai__{task}", direction="maximize")
    study.set_user_attr("pruner", "none")
    trial = study.ask()
    sampler("cai")(trial, 1, 1, {})
    study.tell(trial, -300.0)
    file = tmp_path / "cai.yml"
    shutil.copy(config_file("cai"), file)
    tune.apply_best("thesis", "cai", task, file=file, folder="kept")
    text = file.read_text()
    assert f"of study thesis__cai__{task} (benchmarks/studies/kept/cai__{task}.log.gz)" in text
    assert "experiments/optuna-studies.md" in text


def test_tune_queues_the_shipped_settings_once_and_the_zoo_runs_them_first(tmp_path):
    import optuna

    from benchmarks import tune
    from sb3_contcontrol.zoo import build_model
    from sb3_contcontrol.zoo.hyperparams_opt import convert_params, sampler

    # CAI's obstacle entry, which the space expresses (its tracking entry pairs a constant critic rate
    # with a decaying actor rate, which it does not: no warm start there).
    task = "ThesisTrackingObstacle-v0"
    assert not tune.warm_start(tmp_path / "tracking.log", "thesis", "cai", "ThesisTracking-v0")
    path = tmp_path / "study.log"
    assert tune.warm_start(path, "thesis", "cai", task)
    assert not tune.warm_start(path, "thesis", "cai", task)  # once per study
    assert not tune.warm_start(tmp_path / "other.log", "thesis", "cai", task, trials=0)  # finished
    storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(path)))
    study = optuna.load_study(study_name=f"thesis__cai__{task}", storage=storage)
    (waiting,) = study.get_trials(states=(optuna.trial.TrialState.WAITING,))
    # The zoo's sampler asks for these names: the queued values fix every one of them.
    trial = study.ask()
    sampled = sampler("cai")(trial, 1, 1, {})
    assert trial.params == waiting.system_attrs["fixed_params"] and trial.user_attrs["shipped"] == "thesis/cai.yml"
    model, _ = build_model("cai", task, hyperparams=sampled)
    shipped, _ = build_model("cai", task)
    assert model.gamma == pytest.approx(shipped.gamma) and model.reward_scale == pytest.approx(shipped.reward_scale)
    for progress in (1.0, 0.5):  # σ as a schedule (the obstacle entry's decays from lin_<σ>) or a constant
        sigmas = [
            m.exploration_std(progress) if callable(m.exploration_std) else m.exploration_std for m in (model, shipped)
        ]
        assert sigmas[0] == pytest.approx(sigmas[1])
    assert convert_params(trial.params) == sampled


def test_enqueue_queues_the_file_with_a_probes_values_and_refuses_unknown_names(tmp_path):
    import optuna

    from benchmarks import tune
    from sb3_contcontrol.zoo.config import config_file, load_entry
    from sb3_contcontrol.zoo.hyperparams_opt import sampler, shipped_params

    task = "ThesisTrackingObstacle-v0"
    path = tmp_path / "study.log"
    values = {"net_arch": "64x64", "exploration_std": 0.8, "exploration_schedule": "linear"}
    queued = tune.enqueue(path, "thesis", "cai", task, values)
    assert queued == {**shipped_params(load_entry(config_file("cai"), task), "cai"), **values}
    storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(path)))
    study = optuna.load_study(study_name=f"thesis__cai__{task}", storage=storage)
    trial = study.ask()
    sampled = sampler("cai")(trial, 1, 1, {})
    assert trial.params == queued and trial.user_attrs["enqueued"] == values
    assert sampled["exploration_std"] == "lin_0.8" and sampled["policy_kwargs"]["net_arch"] == [64, 64]
    with pytest.raises(ValueError, match="exploration_sd"):
        tune.enqueue(path, "thesis", "cai", task, {"exploration_sd": 0.8})


def test_a_trial_from_before_the_sigma_schedule_holds_only_a_constant_sigma(tmp_path):
    import re

    from benchmarks import tune
    from sb3_contcontrol.zoo.config import config_file, load_entry
    from sb3_contcontrol.zoo.hyperparams_opt import shipped_params

    task = "ThesisTrackingObstacle-v0"
    text = config_file("cai").read_text()
    start = text.index(f"{task}:")
    files = {}
    for name, sigma in (("constant", "0.3"), ("linear", "lin_0.3")):  # the entry with each kind of σ
        files[name] = tmp_path / f"{name}.yml"
        files[name].write_text(
            text[:start] + re.sub(r"exploration_std: \S+", f"exploration_std: {sigma}", text[start:], count=1)
        )
    assert load_entry(files["linear"], task)["exploration_std"] == "lin_0.3"
    params = shipped_params(load_entry(files["constant"], task), "cai")
    assert params["exploration_schedule"] == "constant"
    before = {k: v for k, v in params.items() if k != "exploration_schedule"}  # a trial of the older space
    assert tune._holds(files["constant"], task, "cai", "thesis", before)
    assert not tune._holds(files["linear"], task, "cai", "thesis", before)
    assert tune._holds(files["linear"], task, "cai", "thesis", {**params, "exploration_schedule": "linear"})


def test_apply_writes_the_best_trial_into_the_entry_and_marks_it(tmp_path, monkeypatch):
    import shutil

    import optuna

    from benchmarks import tune
    from sb3_contcontrol.zoo import build_model
    from sb3_contcontrol.zoo.config import config_file, load_entry
    from sb3_contcontrol.zoo.hyperparams_opt import sampler

    monkeypatch.setattr(tune, "STUDIES", tmp_path / "studies")
    path = tune.journal("thesis", "cai", "ThesisCartPole-v0")
    path.parent.mkdir(parents=True)
    tune.warm_start(path, "thesis", "cai", "ThesisCartPole-v0")
    storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(path)))
    study = optuna.load_study(study_name="thesis__cai__ThesisCartPole-v0", storage=storage)
    shipped = study.ask()
    sampler("cai")(shipped, 1, 1, {})  # the queued values, through the sampler's names
    study.tell(shipped, 500.0)
    tuned = {"learning_rate": 0.0123456, "lr_schedule": "linear", "actor_rate_ratio": 0.5, "one_minus_gamma": 0.0203456,
             "exploration_std": 0.2, "exploration_schedule": "constant", "net_arch": "128",
             "critic_net_arch": "128x128", "reward_scale": 3.0, "activation_fn": "relu"}  # fmt: skip
    study.enqueue_trial(tuned)
    trial = study.ask()
    sampler("cai")(trial, 1, 1, {})
    study.tell(trial, 900.0)
    study.tell(study.ask(), state=optuna.trial.TrialState.FAIL)  # a killed trial: not counted in the command
    file = tmp_path / "cai.yml"
    shutil.copy(config_file("cai"), file)
    assert "trial 1" in tune.apply_best("thesis", "cai", "ThesisCartPole-v0", file=file)
    # The mark counts the trials that did not fail, as --max-total-trials does.
    assert "  # Tuned: trial 1 of 2 of study thesis__cai__ThesisCartPole-v0 (" in file.read_text()
    entry = load_entry(file, "ThesisCartPole-v0")
    assert entry["learning_rate"] == "lin_0.01235" and entry["actor_learning_rate"] == "lin_0.006173"
    assert entry["gamma"] == 0.9797  # to 4 digits, which leaves 1 - γ two: the file still holds the trial
    assert tune._holds(file, "ThesisCartPole-v0", "cai", "thesis", trial.params)
    assert entry["policy_kwargs"] == "dict(net_arch=dict(pi=[128], vf=[128, 128]), activation_fn=nn.ReLU)"
    assert entry["env_kwargs"] == {"reward_mode": "survival"}  # what the trial does not set stays
    assert "(benchmarks/studies/thesis/cai__ThesisCartPole-v0.log.gz), values to 4 digits" in file.read_text()
    assert load_entry(file, "ThesisTracking-v0") == load_entry(config_file("cai"), "ThesisTracking-v0")
    model, _ = build_model("cai", "ThesisCartPole-v0", file)
    assert model.reward_scale == 3.0 and model.exploration_std == 0.2
    # Validation then prefers the shipped trial: the file holds trial 1 now, so trial 0's values go back in;
    # a file that still holds them only gets the mark.
    original = load_entry(config_file("cai"), "ThesisCartPole-v0")
    study.set_user_attr("validation", {"top": 1, "seeds": [101], "steps": 200, "means": {}, "chosen": 0})
    assert "kept" not in tune.apply_best("thesis", "cai", "ThesisCartPole-v0", file)
    entry = load_entry(file, "ThesisCartPole-v0")
    assert entry["learning_rate"] == original["learning_rate"] and entry["gamma"] == original["gamma"]
    assert "  # Tuned: trial 0 of 2 of study thesis__cai__ThesisCartPole-v0" in file.read_text()
    shutil.copy(config_file("cai"), file)
    assert "kept" in tune.apply_best("thesis", "cai", "ThesisCartPole-v0", file)
    assert load_entry(file, "ThesisCartPole-v0") == original and "  # Kept: trial 0 of 2 of study" in file.read_text()


def _empty_cai_tracking_study(tmp_path, monkeypatch, task="ThesisTracking-v0"):
    """A new thesis-mode CAI study of ``task`` in a journal under ``tmp_path`` (tune's STUDIES moved there)."""
    import optuna

    from benchmarks import tune

    monkeypatch.setattr(tune, "STUDIES", tmp_path / "studies")
    path = tune.journal("thesis", "cai", task)
    path.parent.mkdir(parents=True)
    storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(path)))
    study = optuna.create_study(study_name=f"thesis__cai__{task}", storage=storage, direction="maximize")
    return path, study


def test_validation_trains_the_top_trials_on_other_tuning_seeds_and_apply_follows_it(tmp_path, monkeypatch):
    import shutil

    from benchmarks import tune
    from sb3_contcontrol.zoo.config import config_file, load_entry
    from sb3_contcontrol.zoo.hyperparams_opt import sampler

    path, study = _empty_cai_tracking_study(tmp_path, monkeypatch)
    for value, rate in ((-1.0, 0.02), (-2.0, 1e-5)):  # the better trial on seed 100 first
        values = {"learning_rate": rate, "lr_schedule": "constant", "actor_rate_ratio": 1.0, "one_minus_gamma": 0.05}
        study.enqueue_trial({**values, "exploration_std": 0.1, "net_arch": "32", "reward_scale": 1.0})
        trial = study.ask()
        sampler("cai")(trial, 1, 1, {})
        study.tell(trial, value)
    with pytest.raises(ValueError, match="tuning seeds"):
        tune.validate("thesis", "cai", "ThesisTracking-v0", top=2, seeds=[5], steps=200)
    # No trial holds the file's entry (the space cannot express it): it runs as it is, as "shipped".
    chosen, means = tune.validate("thesis", "cai", "ThesisTracking-v0", top=2, seeds=[101], steps=200)
    assert set(means) == {0, 1, "shipped"} and chosen == max(means, key=means.get)
    out = path.with_suffix(".validation.jsonl")
    records = [json.loads(line) for line in out.read_text().splitlines()]
    assert sorted((str(r["trial"]), r["seed"]) for r in records) == [("0", 101), ("1", 101), ("shipped", 101)]
    assert tune.validate("thesis", "cai", "ThesisTracking-v0", top=2, seeds=[101], steps=200) == (chosen, means)
    # A trial's run under other settings (the file has since changed a key the trial does not set) or
    # on a seed not asked for does not count toward its mean.
    flipped = {"sampled": "executed"}.get(records[0]["settings"].get("improve_toward"), "sampled")
    stale = {**records[0], "settings": {**records[0]["settings"], "improve_toward": flipped}, "final_score": 99.0}
    other_seed = {**records[0], "seed": 102, "final_score": 99.0}
    out.write_text(out.read_text() + json.dumps(stale) + "\n" + json.dumps(other_seed) + "\n")
    assert tune.validate("thesis", "cai", "ThesisTracking-v0", top=2, seeds=[101], steps=200) == (chosen, means)
    out.write_text("\n".join(json.dumps(r) for r in records) + "\n")
    shipped_rate = load_entry(config_file("cai"), "ThesisTracking-v0")["learning_rate"]

    def validate_with(scores, fresh=True):  # the runs on file, their scores replaced: no run is redone
        lines = [json.dumps({**r, "final_score": scores[r["trial"]]}) for r in records]
        out.write_text("\n".join(lines) + "\n")
        file = tmp_path / "cai.yml"
        if fresh:
            shutil.copy(config_file("cai"), file)
        result = tune.validate("thesis", "cai", "ThesisTracking-v0", top=2, seeds=[101], steps=200)
        tune.apply_best("thesis", "cai", "ThesisTracking-v0", file)
        return result[0], load_entry(file, "ThesisTracking-v0")["learning_rate"], file.read_text()

    chosen, rate, text = validate_with({0: -3.0, 1: -2.0, "shipped": -4.0})
    assert chosen == 1 and rate == 1e-05 and "chosen on tuning seeds 101;" in text  # a float, also when small (1.0e-05)
    chosen, rate, text = validate_with({0: -3.0, 1: -2.0, "shipped": -1.0})
    assert chosen == "shipped" and rate == shipped_rate and "validated above the top trials" in text
    chosen, rate, text = validate_with({0: -3.0, 1: -2.0, "shipped": -4.0}, fresh=False)  # over the "kept" mark
    assert chosen == 1 and rate == 1e-05 and "kept" not in text.split("ThesisTrackingObstacle-v0:")[0]


def test_validation_weighs_an_enqueued_point_whatever_its_rank(tmp_path, monkeypatch):
    from benchmarks import tune
    from sb3_contcontrol.zoo.hyperparams_opt import sampler

    path, study = _empty_cai_tracking_study(tmp_path, monkeypatch)
    for value, rate, attrs in ((-1.0, 0.02, {}), (-2.0, 0.01, {}), (-3.0, 1e-5, {"enqueued": {"learning_rate": 1e-5}})):
        values = {"learning_rate": rate, "lr_schedule": "constant", "actor_rate_ratio": 1.0, "one_minus_gamma": 0.05}
        study.enqueue_trial({**values, "exploration_std": 0.1, "net_arch": "32", "reward_scale": 1.0}, user_attrs=attrs)
        trial = study.ask()
        sampler("cai")(trial, 1, 1, {})
        study.tell(trial, value)
    _, means = tune.validate("thesis", "cai", "ThesisTracking-v0", top=1, seeds=[101], steps=200)
    assert set(means) == {0, 2, "shipped"}  # the best trial, the enqueued one (last), the file's entry


def test_cart_pole_validation_chooses_the_trial_that_solves_most_seeds(tmp_path, monkeypatch):
    from benchmarks import tune
    from sb3_contcontrol.zoo.hyperparams_opt import sampler

    task = "ThesisCartPole-v0"
    path, study = _empty_cai_tracking_study(tmp_path, monkeypatch, task)
    for value, rate in ((1000.0, 0.02), (900.0, 0.002)):
        values = {"learning_rate": rate, "lr_schedule": "constant", "actor_rate_ratio": 1.0, "one_minus_gamma": 0.05}
        study.enqueue_trial({**values, "exploration_std": 0.1, "net_arch": "32", "reward_scale": 1.0})
        trial = study.ask()
        sampler("cai")(trial, 1, 1, {})
        study.tell(trial, value)
    tune.validate("thesis", "cai", task, top=2, seeds=[101, 102], steps=200)
    out = path.with_suffix(".validation.jsonl")
    records = [json.loads(line) for line in out.read_text().splitlines()]
    # trial 0 solves one seed of two (mean 700), trial 1 none, though its mean is higher (900)
    scores = {(0, 101): 1000.0, (0, 102): 400.0, (1, 101): 950.0, (1, 102): 850.0}
    lines = []
    for r in records:
        score = scores.get((r["trial"], r["seed"]), 100.0)  # the file's entry, run as it is: far behind
        lines.append(json.dumps({**r, "final_score": score, "solved": score >= 1000.0}))
    out.write_text("\n".join(lines) + "\n")
    chosen, means = tune.validate("thesis", "cai", task, top=2, seeds=[101, 102], steps=200)
    assert means[1] > means[0] and chosen == 0
    assert study.user_attrs["validation"]["solved"]["0"] == 0.5  # JSON keys


def test_validation_always_weighs_the_files_entry_as_the_trial_that_holds_it(tmp_path, monkeypatch):

    from benchmarks import tune
    from sb3_contcontrol.zoo.config import config_file, load_entry
    from sb3_contcontrol.zoo.hyperparams_opt import sampler, shipped_params

    task = "ThesisTrackingObstacle-v0"  # CAI's entry there is one the space expresses (ReLU units)
    path, study = _empty_cai_tracking_study(tmp_path, monkeypatch, task)
    in_file = shipped_params(load_entry(config_file("cai"), task), "cai")
    other = {**in_file, "learning_rate": 0.002}
    for values, value in ((other, -1.0), (in_file, -2.0)):  # the file's entry (an earlier apply's) is not on top
        study.enqueue_trial(values)
        trial = study.ask()
        sampler("cai")(trial, 1, 1, {})
        study.tell(trial, value)
    chosen, means = tune.validate("thesis", "cai", task, top=1, seeds=[101], steps=200)
    assert set(means) == {0, 1}  # trial 1 holds the file's entry: it competes, and nothing runs "as it is"
    # A trial from before the space had units ran with the default, tanh: not the file's ReLU entry.
    assert in_file["activation_fn"] == "relu"
    before_units = {name: value for name, value in in_file.items() if name != "activation_fn"}
    assert not tune._holds(config_file("cai"), task, "cai", "thesis", before_units)
    assert not tune._holds(config_file("cai"), task, "cai", "thesis", {**in_file, "activation_fn": "tanh"})
    tanh_entry = shipped_params(load_entry(config_file("cai"), "ThesisCartPole-v0"), "cai")  # the default units
    before_units = {name: value for name, value in tanh_entry.items() if name != "activation_fn"}
    assert tanh_entry["activation_fn"] == "tanh"
    assert tune._holds(config_file("cai"), "ThesisCartPole-v0", "cai", "thesis", before_units)
    # A trial from before improve_toward joined the space runs with the file's value: it holds the entry.
    assert in_file["improve_toward"] == "sampled"
    before_option = {name: value for name, value in in_file.items() if name != "improve_toward"}
    assert tune._holds(config_file("cai"), task, "cai", "thesis", before_option)
    assert not tune._holds(config_file("cai"), task, "cai", "thesis", {**in_file, "improve_toward": "executed"})


def test_tune_applies_what_its_validation_chose_when_given_both(tmp_path, monkeypatch):
    from benchmarks import tune

    monkeypatch.setattr(tune, "STUDIES", tmp_path / "studies")
    task = "ThesisTrackingObstacle-v0"
    path = tune.journal("thesis", "cai", task, "kept")
    path.parent.mkdir(parents=True)
    path.write_text("")
    calls = []
    monkeypatch.setattr(tune, "validate", lambda *args: calls.append(("validate", args[:3])) or (7, {7: -1.0}))
    monkeypatch.setattr(tune, "apply_best", lambda *args, **kw: calls.append(("apply", args, kw)) or "applied")
    monkeypatch.setattr(tune, "summary", lambda *args: "")
    argv = ["--mode", "thesis", "--folder", "kept", "--algos", "cai", "--tasks", task, "--validate", "5"]
    tune.main(argv)
    assert calls == [("validate", ("thesis", "cai", task))]  # --validate alone writes no file
    calls.clear()
    tune.main([*argv, "--apply"])
    assert calls == [("validate", ("thesis", "cai", task)), ("apply", ("thesis", "cai", task), {"folder": "kept"})]
