# Thesis mode (online SGD, one update per step, no replay, no target networks): ADHDP delayed (adhdp-delayed).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see docs/benchmarks.md).

ThesisTracking-v0:
  # Tuned: study thesis__adhdp-delayed__ThesisTracking-v0 (benchmarks/studies/thesis/adhdp-delayed__ThesisTracking-v0.log),
  # trial 18 of 25, tuning seed 100, values to 4 digits.
  # Chosen by validation: the top trials trained again on tuning seeds 101 102 103, the best mean
  # (the top trial on seed 100 alone: 21); python -m benchmarks.tune --validate 3 --validation-seeds 101 102 103 --mode thesis --algos adhdp-delayed --tasks ThesisTracking-v0
  # (On seeds 101-106, --validate 4: these settings -0.45, the other top trials -0.49 to -1.90.)
  # Command: python -m benchmarks.tune --mode thesis --algos adhdp-delayed --tasks ThesisTracking-v0 --trials 24
  # One layer of 64 ReLU hidden units instead of 64 + 64 tanh (not in the search space): on tuning seeds 101-106
  # -0.34 to -0.42 per step (mean -0.37; the trial's network -0.45); python -m benchmarks.learning --methods
  # ADHDP-delayed --tasks ThesisTracking-v0 --first-seed 101 --seeds 6
  # --set policy_kwargs='"dict(net_arch=[64], activation_fn=nn.ReLU)"' (docs/adhdp.md).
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
  # Tuned: study thesis__adhdp-delayed__ThesisTrackingObstacle-v0 (benchmarks/studies/thesis-sigma-schedule/adhdp-delayed__ThesisTrackingObstacle-v0.log),
  # trial 45 of 48, tuning seed 100, values to 4 digits.
  # Chosen by validation: the top trials trained again on tuning seeds 101 102 103 104 105 106, the best mean
  # (the top trial on seed 100 alone: 44); python -m benchmarks.tune --validate 5 --validation-seeds 101 102 103 104 105 106 --mode thesis --folder thesis-sigma-schedule --pruner none --algos adhdp-delayed --tasks ThesisTrackingObstacle-v0
  # Command: python -m benchmarks.tune --mode thesis --folder thesis-sigma-schedule --pruner none --algos adhdp-delayed --tasks ThesisTrackingObstacle-v0 --trials 48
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
  # Tuned: study thesis__adhdp-delayed__ThesisCartPole-v0 (benchmarks/studies/thesis/adhdp-delayed__ThesisCartPole-v0.log),
  # trial 0 (the file's settings when the study began) of 24, tuning seed 100, values to 4 digits.
  # Chosen by validation: the top trials trained again on tuning seeds 101 102 103, the best mean
  # (the top trial on seed 100 alone: 21); python -m benchmarks.tune --validate 3 --validation-seeds 101 102 103 --mode thesis --algos adhdp-delayed --tasks ThesisCartPole-v0
  # Command: python -m benchmarks.tune --mode thesis --algos adhdp-delayed --tasks ThesisCartPole-v0 --trials 24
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
