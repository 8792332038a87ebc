# Thesis mode (online SGD, one update per step, no replay, no target networks): Critic Actor Improvement (cai; cai-var.yml is CACLA+Var).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see experiments/optuna-studies.md).

ThesisTracking-v0:
  # Tuned: trial 34 of 72 of study thesis__cai__ThesisTracking-v0 (benchmarks/studies/thesis/cai__ThesisTracking-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-112; experiments/cai-tracking.md (with changes beside the study: see there)
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.9322
  exploration_std: 0.4713
  learning_rate: 0.09674
  actor_learning_rate: lin_0.006973
  reward_scale: 0.1093
  improve_toward: sampled  # chosen on tuning seeds 100-108 (experiments/cai-tracking.md)
  policy_kwargs: "dict(net_arch=[64], activation_fn=nn.ReLU)"

ThesisTrackingObstacle-v0:
  # Tuned: trial 45 of 48 of study thesis__cai__ThesisTrackingObstacle-v0 (benchmarks/studies/thesis-sigma-schedule/cai__ThesisTrackingObstacle-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-106; experiments/cai-obstacle.md
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.889
  exploration_std: lin_1.993
  learning_rate: 0.01544
  actor_learning_rate: 0.01344
  reward_scale: 0.7164
  improve_toward: sampled
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"

ThesisCartPole-v0:
  # Kept: trial 3 of 24 of study thesis__cai__ThesisCartPole-v0 (benchmarks/studies/thesis/cai__ThesisCartPole-v0.log.gz) is these settings; experiments/optuna-studies.md
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.3  # tuned for CAI, seeds 100-101
  learning_rate: 0.01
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
  policy_kwargs: "dict(net_arch=[64])"
