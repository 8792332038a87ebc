"""The investigations of the research record run end to end on a tiny budget."""

import json
import sys

import numpy as np
import pytest

from benchmarks import learning


def test_ladder_runs_its_rungs_and_writes_the_table(tmp_path, monkeypatch):
    from experiments import ladder

    out = tmp_path / "ladder.jsonl"
    argv = ["ladder", "--seeds", "1", "--steps", "200", "--rungs", "DDPG", "C", "--jobs", "1", "--out", str(out)]
    monkeypatch.setattr(sys, "argv", argv)
    ladder.main()
    records = learning.load(out)
    assert sorted((r["method"], r["mode"] or "") for r in records) == [("ADHDP", "replay"), ("DDPG", "")]
    adhdp = next(r for r in records if r["method"] == "ADHDP")
    assert "actor_output='linear'" in adhdp["settings"]["policy_kwargs"]  # rung C: the thesis's linear actor
    text = out.with_suffix(".md").read_text()
    assert "| C |" in text and "| DDPG |" in text and "| A |" not in text  # only the rungs run at this budget


def test_targets_count_only_the_shipped_settings_and_judge_each_task():
    from experiments import targets

    task, method = "ThesisCartPole-v0", "CAI"

    def record(seed, score, solved, **changes):
        *_, overrides, settings, _threads = learning.planned_key(method, task, seed, targets.STEPS, "thesis", None)
        settings = {**json.loads(settings), **changes}
        identity = {"method": method, "task": task, "seed": seed, "steps": targets.STEPS, "mode": "thesis"}
        return {
            **identity,
            "overrides": json.loads(overrides),
            "settings": settings,
            "final_score": score,
            "solved": solved,
        }

    runs = [record(seed, 1000.0, True) for seed in range(9)] + [record(9, 20.0, False)]
    stale = [record(seed, 5.0, False, gamma=0.5) for seed in range(10)]  # settings since replaced
    found = targets.shipped_runs(runs + stale, method, task)
    assert [r["seed"] for r in found] == list(range(10)) and all(r["final_score"] != 5.0 for r in found)
    refs = {"random": 31.6}
    assert targets.verdict(method, task, found, refs)[1:] == ("1/10", "9/10", "met")
    found[0]["solved"] = False  # 8 of 10 solved: CAI's target is 9
    assert targets.verdict(method, task, found, refs)[3] == "not met"
    assert targets.verdict("IA", task, found, refs)[3] == "met"  # the other variants need 5
    found[1]["final_score"] = 10.0  # a second seed worse than random
    assert targets.verdict("IA", task, found, refs)[3] == "not met"
    tracking = [{**r, "task": "ThesisTracking-v0", "final_score": -0.3} for r in found]
    assert targets.verdict("CAI", "ThesisTracking-v0", tracking, {"random": -4.9})[3] == "not met"
    assert targets.verdict("CAI-var", "ThesisTracking-v0", tracking, {"random": -4.9})[3] == "met"
    assert targets._same_value("lin_0.006670") == targets._same_value("lin_0.00667")
    # --matrix's cells (the README's table): the mean, the solved seeds, the seeds worse than random, the verdict
    cell = targets.matrix_cell(task, found, targets.verdict("IA", task, found, refs))
    assert cell == "8/10 solved, mean 803 steps, 2/10 worse than random: not met"
    assert targets.matrix_cell("ThesisTracking-v0", tracking, ("", "0/10", "", "met")) == "-0.300 a step: met"


def test_defaults_plans_each_candidate_apart_and_tables_only_the_defaults():
    from experiments import defaults

    def record(name, seed, score, overrides=None):
        return {
            "class": name,
            "seed": seed,
            "final_score": score,
            "overrides": overrides or {},
            "defaults_digest": defaults.defaults_digest(name),
        }

    records = [record("CAI", 0, 1000.0), record("CAI", 1, 200.0), record("CAI", 100, 5.0, {"gamma": 0.9})]
    assert defaults.plan(records, ["CAI"], range(3), {}) == [("CAI", 2)]
    assert defaults.plan(records, ["CAI"], range(100, 102), {"gamma": 0.9}) == [("CAI", 101)]
    assert defaults.plan(records, ["CAI"], range(100, 101), {"gamma": 0.8}) == [("CAI", 100)]
    records.append(record("CAI", 100, 7.0))  # a tuning seed without overrides: not a default's evaluation
    row = next(line for line in defaults.table(records).splitlines() if line.startswith("| CAI"))
    assert row == "| CAI | 2 | 600 | 600 ± 400 | 1000, 200 |"


def test_defaults_table_prints_the_runs_on_file_and_runs_nothing(tmp_path, monkeypatch, capsys):
    from experiments import defaults

    out = tmp_path / "runs.jsonl"
    record = {"class": "CAI", "seed": 0, "final_score": 1000.0, "overrides": {}}  # saved without a digest
    out.write_text(json.dumps(record) + "\n")
    monkeypatch.setattr(defaults, "run", lambda *args: pytest.fail("--table ran a run"))
    defaults.main(["--table", "--out", str(out)])
    row = next(line for line in capsys.readouterr().out.splitlines() if line.startswith("| CAI"))
    assert row == "| CAI (no digest) | 1 | 1000 | 1000 ± 0 | 1000 |"


def test_defaults_runs_a_class_again_after_its_default_changed_and_tables_the_runs_apart(monkeypatch, request):
    from benchmarks import configs
    from experiments import defaults

    request.addfinalizer(defaults.defaults_digest.cache_clear)  # no patched digest outlives the test

    def record(seed, score, **stamp):
        return {"class": "CAI", "seed": seed, "final_score": score, "overrides": {}, **stamp}

    today = defaults.defaults_digest("CAI")
    records = [
        record(0, 1000.0, defaults_digest=today),
        record(1, 500.0, defaults_digest="0123456789abcdef"),  # made before a default changed
        record(2, 100.0),  # saved before records carried a digest
    ]
    assert defaults.plan(records, ["CAI"], range(3), {}) == [("CAI", 1)]
    lines = defaults.table(records).splitlines()
    assert "| CAI | 1 | 1000 | 1000 ± 0 | 1000 |" in lines
    assert "| CAI (no digest) | 1 | 100 | 100 ± 0 | 100 |" in lines
    assert lines[-1] == "1 runs made with defaults since changed are left out."
    assert defaults.defaults_digest("DDPG") != defaults.defaults_digest("ADHDP")

    # a changed default, in a signature or where n_steps=None resolves in the constructor's body, changes the digest
    found = configs.constructor_defaults("CAI")
    defaults.defaults_digest.cache_clear()
    monkeypatch.setattr(configs, "constructor_defaults", lambda method: {**found, "algorithm.gamma": "0.9"})
    assert defaults.defaults_digest("CAI") != today
    monkeypatch.undo()
    defaults.defaults_digest.cache_clear()
    assert defaults.defaults_digest("CAI") == today
    monkeypatch.setattr("sb3_contcontrol.common.off_policy.REPLAY_N_STEPS", 5)
    defaults.defaults_digest.cache_clear()
    assert defaults.defaults_digest("CAI") != today
    assert defaults.plan([{**r, "defaults_digest": today} for r in records], ["CAI"], range(3), {}) == [
        ("CAI", 0),
        ("CAI", 1),
        ("CAI", 2),
    ]


def test_defaults_candidate_policy_kwargs_string_is_parsed_as_the_zoo_files_are():
    from torch import nn

    from experiments import defaults

    kwargs = defaults.constructor_kwargs({"policy_kwargs": "dict(net_arch=[32], activation_fn=nn.ReLU)", "gamma": 0.9})
    assert kwargs == {"policy_kwargs": {"net_arch": [32], "activation_fn": nn.ReLU}, "gamma": 0.9}
    assert defaults.constructor_kwargs(None) == {}
    with pytest.raises(ValueError, match="policy_kwargs"):
        defaults.constructor_kwargs({"policy_kwargs": "dict(activation_fn=os.system)"})


def test_obstacle_anatomy_tells_a_detour_from_waiting_behind_the_wall():
    import gymnasium as gym

    from experiments.obstacle import TASK, anatomy
    from sb3_contcontrol.envs import DetourPursuitPolicy, GreedyPursuitPolicy

    env = gym.make(TASK)
    greedy, detour = anatomy(GreedyPursuitPolicy(env), n_episodes=3), anatomy(DetourPursuitPolicy(env), n_episodes=3)
    assert greedy["blocked_per_episode"] > 50 and detour["blocked_per_episode"] == 0
    assert greedy["behind_share"] > 3 * detour["behind_share"] > 0
    assert greedy["behind_distance"] > detour["behind_distance"]
    for result in (greedy, detour):  # the score is the mean of the two parts, weighted by their shares
        share = result["behind_share"]
        parts = share * result["behind_distance"] + (1 - share) * result["open_distance"]
        assert result["score"] == pytest.approx(-parts)


def test_the_trace_lists_the_first_evaluation_episodes_steps_behind_the_wall():
    import gymnasium as gym

    from experiments.obstacle import TASK, anatomy, behind_the_wall, trace_table
    from sb3_contcontrol.envs import GreedyPursuitPolicy

    greedy = GreedyPursuitPolicy(gym.make(TASK))
    steps, first_episode = behind_the_wall(greedy), anatomy(greedy, n_episodes=1)
    assert len(steps) == round(300 * first_episode["behind_share"]) > 30
    assert np.mean([row["distance"] for row in steps]) == pytest.approx(first_episode["behind_distance"])
    assert 0 < sum(row["blocked"] for row in steps) <= first_episode["blocked_per_episode"]
    assert [row["step"] for row in steps] == sorted({row["step"] for row in steps})
    table = trace_table("greedy pursuit", steps, every=3).splitlines()
    assert len(table) == 3 + len(steps[::3]) and table[3].startswith(f"| {steps[0]['step']} |")


def test_a_taught_model_explores_round_detour_pursuits_action():
    import gymnasium as gym

    from experiments.obstacle import TASK, teach
    from sb3_contcontrol import CAI
    from sb3_contcontrol.envs import DetourPursuitPolicy

    model = CAI("MlpPolicy", TASK, online=True, learning_starts=0, exploration_std=0.0, seed=0)
    model.learn(5)  # sets _last_obs
    own = model._sample_action(0)[1]
    teach(model, 1.0, seed=0, steps=100)
    taught = model._sample_action(0)[1]
    expected = DetourPursuitPolicy(gym.make(TASK)).predict(model._last_obs)[0]
    np.testing.assert_allclose(taught, expected, atol=1e-6)
    assert not np.allclose(own, expected)


def test_teaching_takes_whole_episodes():
    import gymnasium as gym
    import torch as th

    from experiments.obstacle import TASK, teach
    from sb3_contcontrol import CAI
    from sb3_contcontrol.envs import DetourPursuitPolicy

    model = CAI("MlpPolicy", TASK, online=True, learning_starts=0, exploration_std=0.0, seed=0)
    observation = model.env.reset()
    detour = DetourPursuitPolicy(gym.make(TASK)).predict(observation)[0]
    teach(model, 0.5, seed=1, steps=3000)
    taught = []
    for episode in range(10):
        flags = set()
        for step in (0, 150, 299):
            model.num_timesteps = 300 * episode + step
            center = model._exploration_center_action(th.as_tensor(observation)).numpy()
            flags.add(bool(np.allclose(center, detour, atol=1e-6)))
        assert len(flags) == 1  # the whole episode is taught, or none of it
        taught += flags
    assert 0 < sum(taught) < 10


def test_tracking_anatomy_separates_catching_up_from_following():
    import gymnasium as gym

    from experiments.tracking import TASK, following
    from sb3_contcontrol.envs import GreedyPursuitPolicy

    greedy = GreedyPursuitPolicy(gym.make(TASK))

    class Slow:  # greedy pursuit's direction at 40% of its speed: 0.1 per axis, the target's own speed
        def predict(self, observation, deterministic=True):
            return 0.4 * greedy.predict(observation)[0], None

    fast, slow = following(greedy, n_episodes=3), following(Slow(), n_episodes=3)
    assert fast["caught"] == 1.0 and fast["following"] < 0.01
    assert slow["catch_up"] > 2 * fast["catch_up"] > 0
    assert 0.25 <= fast["speed"] <= 0.25 * np.sqrt(2) + 1e-9  # the larger axis at full speed
    assert slow["speed"] == pytest.approx(0.4 * fast["speed"], rel=0.2)
    assert slow["score"] < fast["score"]


def test_the_ddpg_reference_is_set_up_as_adhdps_plain_constructor():
    import torch as th
    from stable_baselines3 import DDPG

    from experiments.defaults import TASK, ddpg_as_adhdp
    from sb3_contcontrol import ADHDP

    adhdp, ddpg = ADHDP("MlpPolicy", TASK), DDPG("MlpPolicy", TASK, **ddpg_as_adhdp())
    for name in ("buffer_size", "learning_starts", "batch_size", "tau", "gamma", "gradient_steps", "n_steps"):
        assert getattr(ddpg, name) == getattr(adhdp, name), name
    assert ddpg.replay_buffer.n_steps == adhdp.replay_buffer.n_steps == 3  # both sample three-step returns
    # One schedule, 0.001 decaying to 0 over the run: DDPG's rate, ADHDP's critic's and its actor's.
    for progress, rate in ((1.0, 1e-3), (0.5, 5e-4), (0.0, 0.0)):
        assert ddpg.lr_schedule(progress) == adhdp.lr_schedule(progress) == adhdp.actor_lr_schedule(progress)
        assert adhdp.lr_schedule(progress) == pytest.approx(rate)

    assert ddpg.train_freq.frequency == adhdp.train_freq.frequency
    assert ddpg.action_noise._sigma.tolist() == [adhdp.exploration_std]

    def hidden(module):  # the layers before the output layer: sizes and activations
        leaves = [m for m in module.modules() if not list(m.children()) and not isinstance(m, th.nn.Flatten)]
        shown = [(type(m).__name__, getattr(m, "out_features", None)) for m in leaves]
        return shown[: max(i for i, (name, _) in enumerate(shown) if name == "Linear")]

    assert hidden(ddpg.actor) == hidden(adhdp.actor) == [("Linear", 64), ("ReLU", None)] * 2
    assert hidden(ddpg.critic) == hidden(adhdp.critic)


def test_defaults_monitor_counts_every_training_episode_by_how_it_ended():
    from stable_baselines3.common.callbacks import ConvertCallback

    from experiments import defaults
    from sb3_contcontrol import CAI

    model = CAI("MlpPolicy", defaults.TASK, seed=0, learning_starts=0)
    monitor = defaults.training_monitor(150)
    episodes = []

    def count(_locals, _globals):
        episodes.append(int(_locals["dones"].sum()))
        return True

    model.learn(300, callback=[monitor, ConvertCallback(count)])
    assert [t for t, _ in monitor.curve] == [150, 300]
    assert all(1 <= score <= 1000 for _, score in monitor.curve)
    assert [row[0] for row in monitor.endings] == [150, 300]
    # an untrained policy drops the pole within 300 steps, several times: each ending counted once
    assert sum(sum(row[1:]) for row in monitor.endings) == sum(episodes) > 1


def test_distillation_regresses_the_actor_onto_the_teacher():
    import gymnasium as gym
    import torch as th

    from benchmarks.learning import build_model
    from experiments.distill import fit, reference, rollout
    from sb3_contcontrol.envs import DetourPursuitPolicy

    env = gym.make("ThesisTrackingObstacle-v0")
    teacher = reference("ThesisTrackingObstacle-v0", env)
    assert isinstance(teacher, DetourPursuitPolicy)
    states = rollout(env, lambda seen: teacher.predict(seen)[0], seed=20_000)
    assert states.shape == (300, 4)
    labels = teacher.predict(states)[0]
    actor = build_model("CAI", "ThesisTrackingObstacle-v0", seed=0).policy.actor
    with th.no_grad():
        before = float(((actor(th.as_tensor(states)) - th.as_tensor(labels)) ** 2).mean())
    after = fit(actor, states, labels, epochs=30, batch_size=64, seed=0)
    assert after < before / 4


def test_distillation_records_the_states_of_every_round():
    from experiments.distill import distill

    record = distill("CAI", "ThesisTracking-v0", seed=0, rounds=2, episodes=1, epochs=1)
    assert record["states"] == 600 and len(record["losses"]) == 2
    assert record["net_arch"] == [64] and record["activation_fn"] == "ReLU"  # the shipped tracking actor
    assert np.isfinite(record["score"]) and record["score"] < 0.0 and 0.0 <= record["caught"] <= 1.0


@pytest.mark.parametrize("mode", ["replay", "thesis"])
@pytest.mark.parametrize("better", [True, False])
def test_the_q_judged_ablation_moves_the_actor_only_toward_actions_q_ranks_above_its_own(better, mode):
    import torch as th

    from experiments.cai_critic import QJudgedCAI
    from sb3_contcontrol import CAI

    settings = {**CAI.presets[mode], "learning_rate": 1e-12, "actor_learning_rate": 0.1}
    if mode == "replay":
        settings["buffer_size"] = 10
    model = CAI("MlpPolicy", "ThesisTracking-v0", **settings, seed=0)
    model = QJudgedCAI.from_cai(model)
    model.learn(1)  # the logger and the progress
    with th.no_grad():  # Q(s, a) = tanh(tanh(a_x)): the larger the first action, the better
        weight = th.zeros_like(model.q_net[0].weight)
        weight[0, 4] = 1.0
        for layer in model.q_net:
            if isinstance(layer, th.nn.Linear):
                layer.weight.copy_(th.eye(*layer.weight.shape) if layer is not model.q_net[0] else weight)
                layer.bias.zero_()
    observation = np.zeros((1, 4), dtype=np.float32)
    own = model.actor(th.as_tensor(observation))[0, 0].clamp(-1, 1).item()
    tried = np.array([[own + (0.3 if better else -0.3), 0.0]], dtype=np.float32)
    if mode == "replay":
        model.replay_buffer.reset()
        model.replay_buffer.add(observation, observation, tried, np.zeros(1), np.zeros(1), [{}])
    else:  # this step's transition, as collect_rollouts leaves it for the online update
        model._online_transition = (observation, tried, np.zeros(1), observation, np.zeros(1))
    before = [p.clone() for p in model.actor.parameters()]
    model.train(gradient_steps=1, batch_size=1)
    moved = any(not th.equal(a, b) for a, b in zip(before, model.actor.parameters(), strict=True))
    assert moved == better
    if better:
        assert model.actor(th.as_tensor(observation))[0, 0].item() > own


def test_the_q_judged_ablation_steps_q_toward_its_td_target_in_thesis_mode():
    import torch as th

    from experiments.cai_critic import QJudgedCAI
    from sb3_contcontrol import CAI

    model = QJudgedCAI.from_cai(CAI("MlpPolicy", "ThesisTracking-v0", **CAI.presets["thesis"], seed=0))
    assert not hasattr(model, "q_target")  # online: Q bootstraps from itself, no unused target net drawn
    model.learn(1)
    observation, next_observation = np.zeros((1, 4), np.float32), np.full((1, 4), 0.5, np.float32)
    action = np.array([[0.4, -0.2]], np.float32)
    pair = th.as_tensor(np.concatenate((observation, action), axis=1))
    with th.no_grad():
        next_action = model.actor(th.as_tensor(next_observation)).clamp(-1, 1)
        target = 1.0 + model.gamma * model.q_net(th.cat((th.as_tensor(next_observation), next_action), dim=1))
        error_before = (target - model.q_net(pair)).abs().item()
    model._online_transition = (observation, action, np.ones(1), next_observation, np.zeros(1))
    model.train(gradient_steps=1, batch_size=1)
    with th.no_grad():
        assert (target - model.q_net(pair)).abs().item() < error_before


def test_the_critic_ablation_runs_again_a_record_made_with_other_file_settings():
    """A record counts as done only with the settings the files give the run now: a changed
    hyperparameter file (here: its gamma) means the run is made again, not read from the old record."""
    from benchmarks.learning import recorded_entry
    from experiments.cai_critic import runs_to_do

    task = "ThesisTrackingObstacle-v0"
    record = {
        "critic": "state",
        "task": task,
        "mode": "thesis",
        "seed": 101,
        "steps": 100,
        "overrides": {},
        "settings": recorded_entry("CAI", task, {}, "thesis"),
    }
    plan = (["state"], [101, 102], [0.0], task, "thesis", 100, {})
    assert runs_to_do([record], *plan) == [("state", 102, 0.0)]
    older_file = record | {"settings": {**record["settings"], "gamma": 0.5}}
    assert runs_to_do([older_file], *plan) == [("state", 101, 0.0), ("state", 102, 0.0)]
    assert runs_to_do([record], ["action"], [101], [0.0], task, "thesis", 100, {}) == [("action", 101, 0.0)]


@pytest.mark.parametrize("episode_ended", [False, True])
def test_the_traced_cai_ablation_steps_v_along_its_eligibility_trace(episode_ended):
    """TD(λ): e ← γ λ e + ∂V(s)/∂θ, θ ← θ + α δ e, and e ← 0 when an episode ends; checked against
    autograd's ∂V(s)/∂θ over two updates."""
    import torch as th

    from experiments.cai_critic import TracedCAI
    from sb3_contcontrol import CAI

    settings = {**CAI.presets["thesis"], "learning_rate": 0.05, "gamma": 0.9}
    model = TracedCAI.from_cai(CAI("MlpPolicy", "ThesisTracking-v0", **settings, seed=0), trace_lambda=0.7)
    model.learn(1)
    th._foreach_zero_(model._traces)  # start from a fresh trace
    params = model._critic_params
    rng = np.random.default_rng(0)
    states = rng.uniform(-1, 1, size=(3, 1, 4)).astype(np.float32)
    rewards = (np.array([-1.0]), np.array([-2.0]))

    def value_gradient(observation):
        for parameter in params:
            parameter.grad = None
        with th.enable_grad():
            model.critic(th.as_tensor(observation)).sum().backward()
        return [parameter.grad.clone() for parameter in params]

    def td_error(t):
        with th.no_grad():
            values = model.critic(th.as_tensor(np.concatenate((states[t], states[t + 1])))).ravel()
        return float(rewards[t][0] + model.gamma * values[1] - values[0])

    expected_trace = [th.zeros_like(parameter) for parameter in params]
    for t in range(2):
        gradient, delta = value_gradient(states[t]), td_error(t)
        expected_trace = [model.gamma * 0.7 * e + g for e, g in zip(expected_trace, gradient, strict=True)]
        expected = [(p + 0.05 * delta * e).detach() for p, e in zip(params, expected_trace, strict=True)]
        model._online_transition = (states[t], np.zeros((1, 2), np.float32), rewards[t], states[t + 1], np.zeros(1))
        model._episode_ended = episode_ended and t == 0
        model.train(gradient_steps=1, batch_size=1)
        for parameter, value in zip(params, expected, strict=True):
            assert th.allclose(parameter, value, atol=1e-6)
        if episode_ended and t == 0:
            expected_trace = [th.zeros_like(e) for e in expected_trace]
            assert all(not e.any() for e in model._traces)


def test_the_traced_cai_ablation_refuses_replay_mode_and_lambdas_outside_0_1():
    from experiments.cai_critic import TracedCAI
    from sb3_contcontrol import CAI

    with pytest.raises(ValueError, match="trace_lambda=1.0 is out of range"):
        TracedCAI.from_cai(CAI("MlpPolicy", "ThesisTracking-v0", **CAI.presets["thesis"]), 1.0)
    with pytest.raises(ValueError, match="thesis mode"):
        TracedCAI.from_cai(CAI("MlpPolicy", "ThesisTracking-v0", **CAI.presets["replay"]), 0.5)


def test_sigma_shapes_follow_their_formulas_from_the_files_start():
    import argparse

    from experiments.obstacle import TASK, reshape_sigma, shaped_sigma, sigma_shape
    from sb3_contcontrol import CAI

    for progress in (1.0, 0.6, 0.25, 0.0):
        assert shaped_sigma("power", 1.0, 2.0)(progress) == pytest.approx(2.0 * progress)
        assert shaped_sigma("power", 2.0, 2.0)(progress) == pytest.approx(2.0 * progress**2)
        assert shaped_sigma("fraction", 0.5, 2.0)(progress) == pytest.approx(max(0.0, 2.0 * (progress - 0.5) / 0.5))
        assert shaped_sigma("floor", 0.1, 2.0)(progress) == pytest.approx(0.1 + 1.9 * progress)
    assert sigma_shape("fraction:0.8") == ("fraction", 0.8)
    for bad in ("fraction:0", "fraction:1.5", "power:-1", "floor:-0.1", "cosine:1", "power"):
        with pytest.raises(argparse.ArgumentTypeError, match="power:K"):
            sigma_shape(bad)

    from stable_baselines3.common.callbacks import BaseCallback

    class Sigmas(BaseCallback):
        def _on_step(self) -> bool:
            seen.append(self.model._exploration_sigma)
            return True

    seen: list[float] = []
    model = CAI("MlpPolicy", TASK, online=True, learning_starts=0, exploration_std="lin_1.5", seed=0)
    reshape_sigma(model, "fraction", 0.5)
    model.learn(300, callback=Sigmas())  # the run's σ: from 1.5 at its start to 0 at its middle, then 0
    assert seen[0] == pytest.approx(1.5 * (1 - 2 / 300), abs=0.02)
    assert seen[74] == pytest.approx(0.75, abs=0.02) and seen[160:] == [0.0] * 140
    constant = CAI("MlpPolicy", TASK, online=True, learning_starts=0, exploration_std=0.3, seed=0)
    with pytest.raises(ValueError, match="lin_"):
        reshape_sigma(constant, "power", 2.0)


def test_the_reference_cacla_follows_its_two_rules():
    """experiments.cacla_reference, the independent CAI: the critic takes θ_V ← θ_V + α δ ∇V(s) always, the
    actor θ_A ← θ_A + β (u - A(s)) ∇A(s) only when δ > 0 (δ from before the critic's step)."""
    import gymnasium as gym
    import torch as th

    from experiments.cacla_reference import ReferenceCACLA, from_entry

    env = gym.make("ThesisTrackingObstacle-v0")
    learner = ReferenceCACLA(env, 0.9, 0.1, 0.05, 1.0, True, 0.5, [8], [8], seed=3)
    obs, next_obs = np.full(4, 0.1, np.float32), np.full(4, -0.2, np.float32)
    target = np.array([0.7, -0.4], np.float32)
    for reward, moves in ((-10.0, False), (10.0, True)):
        actor = [p.detach().clone() for p in learner.actor.parameters()]
        critic = [p.detach().clone() for p in learner.critic.parameters()]
        s = th.as_tensor(obs)
        value = learner.critic(s).squeeze()
        gradients = th.autograd.grad(value, list(learner.critic.parameters()))
        expected_delta = 0.5 * reward + 0.9 * float(learner.critic(th.as_tensor(next_obs))) - float(value)
        output = learner.actor(s)
        actor_gradients = th.autograd.grad(
            (th.as_tensor(target) - output.detach()).dot(output), list(learner.actor.parameters())
        )
        delta = learner.update(obs, target, reward, next_obs, terminated=False)
        assert delta == pytest.approx(expected_delta, rel=1e-5) and (delta > 0) == moves
        for before, after, gradient in zip(critic, learner.critic.parameters(), gradients, strict=True):
            assert th.allclose(after, before + 0.1 * delta * gradient, atol=1e-6)
        for before, after, gradient in zip(actor, learner.actor.parameters(), actor_gradients, strict=True):
            assert th.allclose(after, before + 0.05 * gradient * moves, atol=1e-6)
    value = float(learner.critic(th.as_tensor(obs)))
    assert learner.update(obs, target, 1.0, next_obs, terminated=True) == pytest.approx(0.5 - value, rel=1e-5)
    with pytest.raises(ValueError, match="variance"):
        from_entry({"online": True, "learning_rate": 0.01, "variance": True}, env, 0)
    with pytest.raises(ValueError, match="constant rate"):
        from_entry({"online": True, "learning_rate": "lin_0.01"}, env, 0)


def test_the_actor_averages_are_the_means_of_the_steps_they_cover():
    """experiments.actor_average: the uniform mean from step k is the mean of the actor's parameters after
    steps k+1, ..., T; the moving average at rate r is p_1, then (1 - r) m + r p_t; scoring with an average
    puts the actor's own parameters back."""
    import torch as th
    from stable_baselines3.common.callbacks import BaseCallback, CallbackList

    from experiments.actor_average import ActorAverages, scored_with
    from sb3_contcontrol import CAI

    class Record(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.seen: list[list[th.Tensor]] = []

        def _on_step(self) -> bool:
            self.seen.append([p.detach().clone() for p in self.model.policy.actor.parameters()])
            return True

    model = CAI("MlpPolicy", "ThesisCartPole-v0", **CAI.presets["thesis"], policy_kwargs=dict(net_arch=[4]), seed=0)
    averages, record = ActorAverages([0, 150], [0.3]), Record()
    model.learn(200, callback=CallbackList([averages, record]))
    assert len(record.seen) == 200 and not th.equal(record.seen[150][-1], record.seen[-1][-1])
    for start in (0, 150):
        expected = [th.stack([step[i] for step in record.seen[start:]]).mean(0) for i in range(len(record.seen[0]))]
        for got, want in zip(averages.uniform(start), expected, strict=True):
            assert th.allclose(got, want, atol=1e-6)
    moving = [p.clone() for p in record.seen[0]]
    for step in record.seen[1:]:
        moving = [(1 - 0.3) * m + 0.3 * p for m, p in zip(moving, step, strict=True)]
    for got, want in zip(averages.ema[0.3], moving, strict=True):
        assert th.allclose(got, want, atol=1e-6)
    own = [p.detach().clone() for p in model.policy.actor.parameters()]
    zeros = [th.zeros_like(p) for p in own]
    zeroed = scored_with(model, zeros, "ThesisCartPole-v0", episodes=1)
    assert all(th.equal(a, b) for a, b in zip(own, model.policy.actor.parameters(), strict=True))
    assert zeroed != scored_with(model, own, "ThesisCartPole-v0", episodes=1)
    with pytest.raises(ValueError, match="rates"):
        ActorAverages([0], [1.5])


def test_a_delayed_actor_stays_still_until_its_share_of_the_run_is_done():
    """``experiments.obstacle --actor-delay``: β is 0 for the first share of the run (the actor's weights do not
    move while the critic's do), the entry's β after (the actor moves)."""
    import argparse

    import torch as th

    from experiments.obstacle import TASK, actor_delay, delay_actor
    from sb3_contcontrol import CAI

    model = CAI("MlpPolicy", TASK, online=True, learning_starts=0, exploration_std=0.5, learning_rate=0.01, seed=0)
    delay_actor(model, 0.5)
    assert model.actor_lr_schedule(1.0) == 0.0 and model.actor_lr_schedule(0.51) == 0.0
    assert model.actor_lr_schedule(0.5) == model.actor_lr_schedule(0.49) == 0.01  # from the half on
    actor, critic = ([p.detach().clone() for p in net.parameters()] for net in (model.actor, model.critic))
    model.learn(200)  # the first half
    assert all(th.equal(a, b) for a, b in zip(actor, model.actor.parameters(), strict=True))
    assert not all(th.equal(a, b) for a, b in zip(critic, model.critic.parameters(), strict=True))
    model.learn(200, reset_num_timesteps=False)  # the run now counts 400 steps: this is its second half
    assert not all(th.equal(a, b) for a, b in zip(actor, model.actor.parameters(), strict=True))
    assert actor_delay("0.35") == 0.35
    for bad in ("1", "-0.1", "half"):
        with pytest.raises(argparse.ArgumentTypeError, match=r"\[0, 1\)"):
            actor_delay(bad)


def test_the_standard_tasks_cost_prices_every_run_of_the_plan():
    from experiments import standard_cost

    acting = {"evaluate": 0.001, "learning_starts": 0}
    methods = {name: {"train": 0.01, **acting} for name in ("TD3", "SAC", "TQC")}
    methods["TD3"]["learning_starts"] = 10_000  # the first half of the budget acts with no update
    methods |= {"CAI thesis": {"train": 0.001, **acting}, "CAI replay": {"train": 0.002, **acting}}
    data = {"date": "d", "steps": 1, "probe": [0.1], "tasks": {"Pendulum-v1": {"budget": 20_000, "methods": methods}}}
    lines = standard_cost.table(data, cap=1_000_000)
    # Each run also acts 10 x 20 + 100 episodes of Pendulum's 200 steps: 60,000 steps at 1 ms, 60 s.
    td3 = 10_000 * 0.01 + (10_000 + 60_000) * 0.001
    sac = 20_000 * 0.01 + 60
    variant = 20_000 * 0.002 + 60  # the dearer thesis column
    hours = ((td3 + 2 * sac) * 10 + 7 * (8 + 10) * variant) / 3600
    row = next(line for line in lines if line.startswith("| Pendulum-v1 |"))
    assert row.endswith(f"| {hours:.0f} |") and "| 20,000 |" in row and "| 10.00 ms |" in row
    capped = standard_cost.table(data, cap=5_000)
    assert "| 5,000 (zoo: 20,000) |" in capped[4]
