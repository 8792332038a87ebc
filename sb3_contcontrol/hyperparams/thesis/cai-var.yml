# Thesis mode (online SGD, one update per step, no replay, no target networks): CACLA+Var (cai-var).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see docs/benchmarks.md).

ThesisTracking-v0:
  # Tuned: study thesis__cai-var__ThesisTracking-v0 (benchmarks/studies/thesis/cai-var__ThesisTracking-v0.log),
  # best of 24 trials (trial 19), tuning seed 100, values to 4 digits.
  # Command: python -m benchmarks.tune --mode thesis --algos cai-var --tasks ThesisTracking-v0 --trials 24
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
  # Tuned: study thesis__cai-var__ThesisTrackingObstacle-v0 (benchmarks/studies/thesis-critic-size/cai-var__ThesisTrackingObstacle-v0.log),
  # trial 29 of 48, tuning seed 100, values to 4 digits.
  # Chosen by validation: the top trials trained again on tuning seeds 101 102 103 104 105 106, the best mean
  # (the top trial on seed 100 alone: 29); python -m benchmarks.tune --validate 5 --validation-seeds 101 102 103 104 105 106 --mode thesis --folder thesis-critic-size --pruner none --algos cai-var --tasks ThesisTrackingObstacle-v0
  # Command: python -m benchmarks.tune --mode thesis --folder thesis-critic-size --pruner none --algos cai-var --tasks ThesisTrackingObstacle-v0 --trials 48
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
  # Study thesis__cai-var__ThesisCartPole-v0 (benchmarks/studies/thesis/cai-var__ThesisCartPole-v0.log): its chosen trial of 25
  # (trial 3) is these settings, queued first; kept as they are.
  # Chosen by validation: the top trials trained again on tuning seeds 101 102 103 104 105 106 107 108 109 110 111 112, the most runs solved, then the best mean
  # (the top trial on seed 100 alone: 3); python -m benchmarks.tune --validate 4 --validation-seeds 101 102 103 104 105 106 107 108 109 110 111 112 --mode thesis --algos cai-var --tasks ThesisCartPole-v0
  # Command: python -m benchmarks.tune --mode thesis --algos cai-var --tasks ThesisCartPole-v0 --trials 24
  # Since changed: the rates decay linearly to 0 (lin_0.01 for 0.01), so that the policy found by
  # mid-run is kept to the end; 12 of 12 solved on tuning seeds 101-112 against 11 of 12 for the
  # constant rate (python -m benchmarks.learning --methods CAI-var --tasks ThesisCartPole-v0 --seeds 12
  # --first-seed 101 --set learning_rate='"lin_0.01"' --out experiments/results/cai-var-cartpole-decay.jsonl).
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
