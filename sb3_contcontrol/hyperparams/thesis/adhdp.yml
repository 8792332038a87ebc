# Thesis mode (online SGD, one update per step, no replay, no target networks): ADHDP (adhdp; adhdp-delayed.yml is the delayed version).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see experiments/optuna-studies.md).

ThesisTracking-v0:
  # Tuned: trial 22 of 24 of study thesis__adhdp__ThesisTracking-v0 (benchmarks/studies/thesis/adhdp__ThesisTracking-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-103; experiments/adhdp-ladder.md (with changes beside the study: see there)
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.9322
  exploration_std: 0.456
  learning_rate: 0.09674
  actor_learning_rate: 0.02496
  reward_scale: 0.1093
  policy_kwargs: "dict(net_arch=[64], activation_fn=nn.ReLU)"

ThesisTrackingObstacle-v0:
  # Tuned: trial 23 of 48 of study thesis__adhdp__ThesisTrackingObstacle-v0 (benchmarks/studies/thesis-sigma-schedule/adhdp__ThesisTrackingObstacle-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-106; experiments/optuna-studies.md
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.8214
  exploration_std: 0.2776
  learning_rate: 0.003573
  actor_learning_rate: 6.539e-05
  reward_scale: 3.496
  policy_kwargs: "dict(net_arch=[32], activation_fn=nn.ReLU)"

ThesisCartPole-v0:
  # Kept: trial 0 of 24 of study thesis__adhdp__ThesisCartPole-v0 (benchmarks/studies/thesis/adhdp__ThesisCartPole-v0.log.gz) is these settings; experiments/optuna-studies.md
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.3
  learning_rate: 0.01
  actor_learning_rate: 0.001  # IA's tuned actor rate; ADHDP itself untuned
  policy_kwargs: "dict(net_arch=[64])"
  env_kwargs:
    reward_mode: survival  # +1 a step: the zoo's evaluations (and Optuna) then see balanced steps

Pendulum-v1:
  policy: MlpPolicy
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
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.5
  learning_rate: 0.01
  actor_learning_rate: 0.001
  policy_kwargs: "dict(net_arch=[64])"
