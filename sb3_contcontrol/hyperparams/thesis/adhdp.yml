# Thesis mode (online SGD, one update per step, no replay, no target networks): ADHDP (adhdp; adhdp-delayed.yml is the delayed version).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see docs/benchmarks.md).

ThesisTracking-v0:
  # Tuned: study thesis__adhdp__ThesisTracking-v0 (benchmarks/studies/thesis/adhdp__ThesisTracking-v0.log),
  # trial 22 of 24, tuning seed 100, values to 4 digits.
  # Chosen by validation: the top trials trained again on tuning seeds 101 102 103, the best mean
  # (the top trial on seed 100 alone: 21); python -m benchmarks.tune --validate 3 --validation-seeds 101 102 103 --mode thesis --algos adhdp --tasks ThesisTracking-v0
  # (On seeds 101-106, --validate 4: these settings -1.56, every other top trial -1.59 to -4.11, each collapsing on 1 to 4 seeds.)
  # Command: python -m benchmarks.tune --mode thesis --algos adhdp --tasks ThesisTracking-v0 --trials 24
  # ReLU hidden units instead of tanh (not in the search space): on tuning seeds 101-106 -0.24 to -0.33 per step,
  # no seed collapsing (tanh: 1 of 6); python -m benchmarks.learning --methods ADHDP --tasks ThesisTracking-v0
  # --first-seed 101 --seeds 6 --set policy_kwargs='"dict(net_arch=[64], activation_fn=nn.ReLU)"' (docs/adhdp.md).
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
  # Tuned: study thesis__adhdp__ThesisTrackingObstacle-v0 (benchmarks/studies/thesis-sigma-schedule/adhdp__ThesisTrackingObstacle-v0.log),
  # trial 23 of 48, tuning seed 100, values to 4 digits.
  # Chosen by validation: the top trials trained again on tuning seeds 101 102 103 104 105 106, the best mean
  # (the top trial on seed 100 alone: 9); python -m benchmarks.tune --validate 5 --validation-seeds 101 102 103 104 105 106 --mode thesis --folder thesis-sigma-schedule --pruner none --algos adhdp --tasks ThesisTrackingObstacle-v0
  # Command: python -m benchmarks.tune --mode thesis --folder thesis-sigma-schedule --pruner none --algos adhdp --tasks ThesisTrackingObstacle-v0 --trials 48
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
  # Study thesis__adhdp__ThesisCartPole-v0 (benchmarks/studies/thesis/adhdp__ThesisCartPole-v0.log): its chosen trial of 25
  # (trial 0) is these settings, queued first; kept as they are.
  # Command: python -m benchmarks.tune --mode thesis --algos adhdp --tasks ThesisCartPole-v0 --trials 24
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
