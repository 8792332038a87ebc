# Thesis mode (online SGD, one update per step, no replay, no target networks): Interpolating Actors (ia; ia-delayed.yml is the delayed version).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see experiments/optuna-studies.md).

ThesisTracking-v0:
  # Tuned: trial 24 of 24 of study thesis__ia__ThesisTracking-v0 (benchmarks/studies/thesis/ia__ThesisTracking-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-103; experiments/interpolating-actors.md
  policy: MlpPolicy
  actor_rule: gradient
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.9162
  exploration_std: 0.4953
  learning_rate: lin_0.08314
  actor_learning_rate: lin_0.001685
  reward_scale: 0.5823
  policy_kwargs: "dict(net_arch=[32], interpolation_points=5, weight_function='square')"

ThesisTrackingObstacle-v0:
  # Tuned: trial 47 of 48 of study thesis__ia__ThesisTrackingObstacle-v0 (benchmarks/studies/thesis/ia__ThesisTrackingObstacle-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-106; experiments/interpolating-actors.md
  policy: MlpPolicy
  actor_rule: gradient
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.8286
  exploration_std: 0.1951
  learning_rate: lin_0.08358
  actor_learning_rate: lin_0.004519
  reward_scale: 0.6368
  policy_kwargs: "dict(net_arch=[32], interpolation_points=5, weight_function='exp', activation_fn=nn.ReLU)"

ThesisCartPole-v0:
  # Kept: trial 0 of 24 of study thesis__ia__ThesisCartPole-v0 (benchmarks/studies/thesis/ia__ThesisCartPole-v0.log.gz) is these settings; experiments/interpolating-actors.md
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.3
  learning_rate: 0.01
  actor_learning_rate: 0.001  # tuned for IA, seed 100
  policy_kwargs: "dict(net_arch=[64], interpolation_points=3, weight_function='exp')"
  env_kwargs:
    reward_mode: survival  # +1 a step: the zoo's evaluations (and Optuna) then see balanced steps

Pendulum-v1:
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 50000
  gamma: 0.95
  exploration_std: 0.2
  learning_rate: lin_0.01
  actor_learning_rate: 0.001
  policy_kwargs: "dict(net_arch=[64], interpolation_points=3, weight_function='exp')"

MountainCarContinuous-v0:
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.5
  learning_rate: 0.01
  actor_learning_rate: 0.001
  policy_kwargs: "dict(net_arch=[64], interpolation_points=3, weight_function='exp')"
