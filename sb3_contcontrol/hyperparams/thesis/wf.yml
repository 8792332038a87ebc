# Thesis mode (online SGD, one update per step, no replay, no target networks): Wire Fitting (wf).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see README).

ThesisTracking-v0:
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.8  # tuned for Wire Fitting, seeds 100-101
  exploration_std: 0.1
  learning_rate: lin_0.03
  policy_kwargs: "dict(net_arch=[64], n_wires=9)"

ThesisTrackingObstacle-v0:
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.8
  exploration_std: 0.1
  learning_rate: lin_0.03
  policy_kwargs: "dict(net_arch=[64], n_wires=9)"

ThesisCartPole-v0:
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.3
  learning_rate: 0.001  # tuned for Wire Fitting, seed 100 (0.01 diverges)
  policy_kwargs: "dict(net_arch=[64], n_wires=9)"
  env_kwargs:
    reward_mode: survival  # +1 a step, as every method's cart pole: the evaluations (and Optuna) see balanced steps

Pendulum-v1:
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 50000
  gamma: 0.95
  exploration_std: 0.2
  learning_rate: lin_0.01
  policy_kwargs: "dict(net_arch=[64], n_wires=9)"

MountainCarContinuous-v0:
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.5
  learning_rate: 0.01
  policy_kwargs: "dict(net_arch=[64], n_wires=9)"
