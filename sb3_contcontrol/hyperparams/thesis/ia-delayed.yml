# Thesis mode (online SGD, one update per step, no replay, no target networks): Interpolating Actors delayed (ia-delayed).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see experiments/optuna-studies.md).

ThesisTracking-v0:
  # Kept: these settings validated above the top trials of study thesis__ia-delayed__ThesisTracking-v0 (benchmarks/studies/thesis/ia-delayed__ThesisTracking-v0.log.gz), chosen on tuning seeds 101-103; experiments/interpolating-actors.md
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.95
  exploration_std: 0.1
  learning_rate: lin_0.03
  actor_learning_rate: 0.001  # tuned for IA, seed 100
  policy_kwargs: "dict(net_arch=[64], interpolation_points=3, weight_function='exp')"

ThesisTrackingObstacle-v0:
  # Tuned: trial 44 of 48 of study thesis__ia-delayed__ThesisTrackingObstacle-v0 (benchmarks/studies/thesis-sigma-schedule/ia-delayed__ThesisTrackingObstacle-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-106; experiments/interpolating-actors.md
  policy: MlpPolicy
  actor_rule: gradient
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.9238
  exploration_std: 0.2566
  learning_rate: lin_0.07785
  actor_learning_rate: lin_0.0009562
  reward_scale: 1.016
  policy_kwargs: "dict(net_arch=[128], interpolation_points=2, weight_function='exp', activation_fn=nn.Tanh)"

ThesisCartPole-v0:
  # Kept: trial 0 of 24 of study thesis__ia-delayed__ThesisCartPole-v0 (benchmarks/studies/thesis/ia-delayed__ThesisCartPole-v0.log.gz) is these settings; experiments/interpolating-actors.md
  policy: MlpPolicy
  actor_rule: normalized  # eq. 3.7, the thesis's rule (the class's default is eq. 3.6's gradient)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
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
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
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
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.5
  learning_rate: 0.01
  actor_learning_rate: 0.001
  policy_kwargs: "dict(net_arch=[64], interpolation_points=3, weight_function='exp')"
