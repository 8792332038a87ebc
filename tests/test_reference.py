"""The reference controllers reported beside learned scores."""

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy

import sb3_contcontrol  # noqa: F401
from sb3_contcontrol.envs import (
    DetourPursuitPolicy,
    GreedyPursuitPolicy,
    LinearCartPolePolicy,
    PlannedPursuitPolicy,
    RandomPolicy,
)


def mean_reward_per_step(env_id, make_policy, seeds):
    env = gym.make(env_id)
    policy = make_policy(env)
    scores = []
    for seed in seeds:
        observation, _ = env.reset(seed=seed)
        rewards, done = [], False
        while not done:
            observation, reward, terminated, truncated, _ = env.step(policy.predict(observation)[0])
            rewards.append(reward)
            done = terminated or truncated
        scores.append(np.mean(rewards))
    return float(np.mean(scores))


def blocked_steps(env, policy, seeds):
    """The episodes of ``seeds`` in which the wall cancelled some of ``policy``'s moves: seed -> how many."""
    blocked = {}
    for seed in seeds:
        observation, _ = env.reset(seed=seed)
        done = False
        while not done:
            observation, _, terminated, truncated, info = env.step(policy.predict(observation)[0])
            if info["blocked"]:
                blocked[seed] = blocked.get(seed, 0) + 1
            done = terminated or truncated
    return blocked


@pytest.mark.parametrize("env_id", ["ThesisTracking-v0", "ThesisTrackingObstacle-v0"])
def test_greedy_pursuit_far_better_than_random(env_id):
    seeds = range(5)
    random_score = mean_reward_per_step(env_id, lambda env: RandomPolicy(env.action_space, seed=0), seeds)
    greedy_score = mean_reward_per_step(env_id, GreedyPursuitPolicy, seeds)
    assert random_score < -4.0
    assert greedy_score > random_score / 2
    if env_id == "ThesisTracking-v0":
        assert greedy_score > -0.5


def test_detour_pursuit_goes_round_the_wall():
    env = gym.make("ThesisTrackingObstacle-v0")
    detour, greedy = DetourPursuitPolicy(env), GreedyPursuitPolicy(env)
    assert blocked_steps(env, detour, range(5)) == {}  # greedy pursuit is blocked on about a third of the steps
    assert mean_reward_per_step(env.spec.id, DetourPursuitPolicy, range(5)) > -0.5
    assert mean_reward_per_step(env.spec.id, GreedyPursuitPolicy, range(5)) < -1.5
    # Below the wall's middle with the target straight above it, the way round is sideways, not up.
    base = env.unwrapped
    base.agent, base.target_angle = np.array([5.0, 4.0]), np.pi / 2 + 0.3
    action = detour.predict(base._observation())[0]
    assert abs(action[0]) == pytest.approx(1.0) and action[0] < 0  # the nearer end, at x = 4
    assert greedy.predict(base._observation())[0][1] > 0.9  # straight at the wall


def test_planned_pursuit_move_is_the_closest_reachable_point():
    """On the plain task its move ends nearest the target's next position of all moves allowed."""
    env = gym.make("ThesisTracking-v0")
    planned, greedy = PlannedPursuitPolicy(env), GreedyPursuitPolicy(env)
    base = env.unwrapped
    rng = np.random.default_rng(0)
    candidates = rng.uniform(-1, 1, size=(2000, 2))
    for seed in range(20):
        env.reset(seed=seed)
        observation = base._observation()
        agent, next_target = greedy._positions(observation[None].astype(np.float64))
        best = planned.predict(observation)[0].astype(np.float64)
        distance = np.linalg.norm(agent[0] + base.max_step * best - next_target[0])
        others = np.linalg.norm(agent[0] + base.max_step * candidates - next_target[0], axis=1)
        assert distance <= others.min() + 1e-6
        straight = np.linalg.norm(agent[0] + base.max_step * greedy.predict(observation)[0] - next_target[0])
        assert distance <= straight + 1e-6


@pytest.mark.parametrize("env_id", ["ThesisTracking-v0", "ThesisTrackingObstacle-v0"])
def test_planned_pursuit_beats_the_pursuit_heuristics_and_never_hits_the_wall(env_id):
    env = gym.make(env_id)
    assert blocked_steps(env, PlannedPursuitPolicy(env), range(5)) == {}
    seeds = range(20)
    score = mean_reward_per_step(env_id, PlannedPursuitPolicy, seeds)
    assert score > mean_reward_per_step(env_id, DetourPursuitPolicy, seeds) + 0.005
    assert score > mean_reward_per_step(env_id, GreedyPursuitPolicy, seeds) + 0.005


def test_planned_pursuit_moves_straight_where_a_per_axis_move_would_enter_the_wall():
    """Seeds 57, 165 and 187 are the episodes of the first 200 where the per-axis move toward a corner
    of the detour ends inside the wall; without the straight fallback the env cancels those moves."""
    env = gym.make("ThesisTrackingObstacle-v0")
    assert blocked_steps(env, PlannedPursuitPolicy(env), (57, 165, 187)) == {}


def test_detour_pursuit_is_greedy_pursuit_without_a_wall():
    env = gym.make("ThesisTracking-v0")
    observations = np.stack([env.reset(seed=seed)[0] for seed in range(8)])
    np.testing.assert_array_equal(
        DetourPursuitPolicy(env).predict(observations)[0], GreedyPursuitPolicy(env).predict(observations)[0]
    )


def test_greedy_pursuit_lands_on_a_close_target():
    env = gym.make("ThesisTracking-v0")
    env.reset(seed=0)
    base = env.unwrapped
    base.agent = base.target + np.array([0.05, -0.05])
    action, _ = GreedyPursuitPolicy(env).predict(base._observation())
    env.step(action)
    assert np.linalg.norm(base.agent - base.target) < 1e-5


def test_linear_controller_balances_twenty_starts():
    env = gym.make("ThesisCartPole-v0")
    policy = LinearCartPolePolicy(env)
    for seed in range(20):
        observation, _ = env.reset(seed=seed)
        done = False
        while not done:
            observation, _, terminated, truncated, info = env.step(policy.predict(observation)[0])
            done = terminated or truncated
        assert not terminated and info["balanced_steps"] == 1000


def test_reference_policies_work_with_evaluate_policy_on_vec_envs():
    vec_env = make_vec_env("ThesisCartPole-v0", n_envs=2, seed=0)
    policy = LinearCartPolePolicy(vec_env.envs[0])
    mean, _ = evaluate_policy(policy, vec_env, n_eval_episodes=2)
    assert mean == 0.0  # failure reward: never failed


def test_controllers_reject_the_wrong_env():
    with pytest.raises(TypeError, match="ThesisCartPoleEnv"):
        LinearCartPolePolicy(gym.make("ThesisTracking-v0"))
    with pytest.raises(TypeError, match="ThesisTrackingEnv"):
        GreedyPursuitPolicy(gym.make("ThesisCartPole-v0"))
