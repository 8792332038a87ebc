# Thesis mode (online SGD, one update per step, no replay, no target networks): CACLA+Var (cai-var).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see README).

ThesisTracking-v0:
  # Tuned: study thesis__cai-var__ThesisTracking-v0 (benchmarks/studies/thesis/cai-var__ThesisTracking-v0.log),
  # best of 24 trials (trial 19), tuning seed 100, 100,000 steps; command: python -m benchmarks.tune --algos cai-var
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
  policy: MlpPolicy
  variance: true  # CACLA+Var
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.95
  exploration_std: 0.1
  learning_rate: lin_0.03
  policy_kwargs: "dict(net_arch=[64])"

ThesisCartPole-v0:
  policy: MlpPolicy
  variance: true  # CACLA+Var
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
