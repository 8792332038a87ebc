# Replay mode (SB3's replay buffer, Adam, Polyak targets): Interpolating Actors delayed (ia-delayed). Untuned defaults; rl-zoo3's format.

ThesisTracking-v0:
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.95
  exploration_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64], interpolation_points=3, weight_function='exp')"

ThesisTrackingObstacle-v0:
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.95
  exploration_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64], interpolation_points=3, weight_function='exp')"

ThesisCartPole-v0:
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.3
  policy_kwargs: "dict(net_arch=[64, 64], interpolation_points=3, weight_function='exp')"
  env_kwargs:
    reward_mode: survival  # +1 a step: the zoo's evaluations (and Optuna) then see balanced steps

Pendulum-v1:
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 50000
  gamma: 0.95
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64], interpolation_points=3, weight_function='exp')"

MountainCarContinuous-v0:
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.5
  policy_kwargs: "dict(net_arch=[64, 64], interpolation_points=3, weight_function='exp')"

# The standard suite's tasks (benchmarks.configs.SUITES['standard']): Pendulum-v1's settings with
# gamma 0.99 and the suite's budget, untuned, the starting point of each task's study.
LunarLanderContinuous-v3:
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64], interpolation_points=3, weight_function='exp')"

InvertedPendulum-v5:
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64], interpolation_points=3, weight_function='exp')"

InvertedDoublePendulum-v5:
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64], interpolation_points=3, weight_function='exp')"

Hopper-v5:
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64], interpolation_points=3, weight_function='exp')"

HalfCheetah-v5:
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64], interpolation_points=3, weight_function='exp')"
