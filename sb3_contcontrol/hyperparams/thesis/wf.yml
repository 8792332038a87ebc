# Thesis mode (online SGD, one update per step, no replay, no target networks): Wire Fitting (wf).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see experiments/optuna-studies.md).

ThesisTracking-v0:
  # Tuned: trial 46 of 48 of study thesis__wf__ThesisTracking-v0 (benchmarks/studies/thesis/wf__ThesisTracking-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-106; experiments/wire-fitting-stabilisers.md
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.8827
  exploration_std: 0.04107
  learning_rate: lin_0.05956
  reward_scale: 0.2101
  advantage_scaling: 0.784
  online_target_tau: null
  policy_kwargs: "dict(net_arch=[64], n_wires=9, smoothing=0.001568, relative_smoothing=False, activation_fn=nn.ReLU)"

ThesisTrackingObstacle-v0:
  # Tuned: trial 47 of 48 of study thesis__wf__ThesisTrackingObstacle-v0 (benchmarks/studies/thesis-sigma-schedule/wf__ThesisTrackingObstacle-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-106; experiments/wire-fitting-stabilisers.md
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.8015
  exploration_std: lin_1.052
  learning_rate: lin_0.01469
  reward_scale: 0.2208
  advantage_scaling: 0.2659
  online_target_tau: null
  policy_kwargs: "dict(net_arch=[64], n_wires=5, smoothing=0.09057, relative_smoothing=False, activation_fn=nn.ReLU)"

ThesisCartPole-v0:
  # Tuned: trial 6 of 24 of study thesis__wf__ThesisCartPole-v0 (benchmarks/studies/thesis/wf__ThesisCartPole-v0.log.gz), values to 4 digits; experiments/wire-fitting-stabilisers.md
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  gamma: 0.9883
  exploration_std: 0.3082
  learning_rate: lin_0.00231  # the trial's rate, decaying linearly to 0: diverged on no tuning seed 100-109 (experiments/wf-cartpole-divergence.md)
  reward_scale: 0.2451
  advantage_scaling: 0.3948
  online_target_tau: null
  policy_kwargs: "dict(net_arch=[64], n_wires=9, smoothing=0.01855, relative_smoothing=False)"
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
