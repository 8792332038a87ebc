# Thesis mode (online SGD, one update per step, no replay, no target networks): ADHDP delayed (adhdp-delayed).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see experiments/optuna-studies.md).

ThesisTracking-v0:
  # Tuned: trial 18 of 24 of study thesis__adhdp-delayed__ThesisTracking-v0 (benchmarks/studies/thesis/adhdp-delayed__ThesisTracking-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-103; experiments/adhdp-ladder.md (with changes beside the study: see there)
  policy: MlpPolicy
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.9283
  exploration_std: 0.09843
  learning_rate: lin_0.02835
  actor_learning_rate: lin_0.0002946
  reward_scale: 0.6176
  policy_kwargs: "dict(net_arch=[64], activation_fn=nn.ReLU)"

ThesisTrackingObstacle-v0:
  # Tuned: trial 45 of 48 of study thesis__adhdp-delayed__ThesisTrackingObstacle-v0 (benchmarks/studies/thesis-sigma-schedule/adhdp-delayed__ThesisTrackingObstacle-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-106; experiments/optuna-studies.md
  policy: MlpPolicy
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.8472
  exploration_std: 0.2116
  learning_rate: lin_0.00112
  actor_learning_rate: lin_0.0009968
  reward_scale: 0.8203
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"

ThesisCartPole-v0:
  # Tuned: trial 0 of 24 of study thesis__adhdp-delayed__ThesisCartPole-v0 (benchmarks/studies/thesis/adhdp-delayed__ThesisCartPole-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-103; experiments/optuna-studies.md
  policy: MlpPolicy
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.3
  learning_rate: 0.01
  actor_learning_rate: 0.001
  reward_scale: 1
  policy_kwargs: "dict(net_arch=[64])"
  env_kwargs:
    reward_mode: survival  # +1 a step: the zoo's evaluations (and Optuna) then see balanced steps

Pendulum-v1:
  policy: MlpPolicy
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 50000
  gamma: 0.95
  exploration_std: 0.2
  learning_rate: lin_0.01
  actor_learning_rate: 0.001
  policy_kwargs: "dict(net_arch=[64])"

MountainCarContinuous-v0:
  policy: MlpPolicy
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.5
  learning_rate: 0.01
  actor_learning_rate: 0.001
  policy_kwargs: "dict(net_arch=[64])"
