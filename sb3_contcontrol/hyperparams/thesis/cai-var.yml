# Thesis mode (online SGD, one update per step, no replay, no target networks): CACLA+Var (cai-var).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see experiments/optuna-studies.md).

ThesisTracking-v0:
  # Tuned: trial 19 of 24 of study thesis__cai-var__ThesisTracking-v0 (benchmarks/studies/thesis/cai-var__ThesisTracking-v0.log.gz), values to 4 digits; experiments/optuna-studies.md
  policy: MlpPolicy
  variance: true  # CACLA+Var
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.8556
  exploration_std: 0.4663
  learning_rate: lin_0.02791
  actor_learning_rate: lin_0.008753
  reward_scale: 151.5
  variance_rate: 0.04801
  policy_kwargs: "dict(net_arch=[64])"

ThesisTrackingObstacle-v0:
  # Tuned: trial 29 of 48 of study thesis__cai-var__ThesisTrackingObstacle-v0 (benchmarks/studies/thesis-critic-size/cai-var__ThesisTrackingObstacle-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-106; experiments/cai-obstacle.md
  policy: MlpPolicy
  variance: true  # CACLA+Var
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.8407
  exploration_std: lin_0.8107
  learning_rate: 0.022
  actor_learning_rate: 0.007587
  reward_scale: 0.3908
  improve_toward: sampled
  variance_rate: 0.0001829
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"

ThesisCartPole-v0:
  # Kept: trial 3 of 24 of study thesis__cai-var__ThesisCartPole-v0 (benchmarks/studies/thesis/cai-var__ThesisCartPole-v0.log.gz) is these settings, chosen on tuning seeds 101-112; experiments/optuna-studies.md (with changes beside the study: see there)
  policy: MlpPolicy
  variance: true  # CACLA+Var
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.3  # tuned for CAI, seeds 100-101
  learning_rate: lin_0.01
  policy_kwargs: "dict(net_arch=[64])"
  env_kwargs:
    reward_mode: survival  # +1 a step: the zoo's evaluations (and Optuna) then see balanced steps

Pendulum-v1:
  policy: MlpPolicy
  variance: true  # CACLA+Var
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
  variance: true  # CACLA+Var
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.5
  learning_rate: 0.01
  policy_kwargs: "dict(net_arch=[64])"
