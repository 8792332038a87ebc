# Thesis mode (online SGD, one update per step, no replay, no target networks): Critic Actor Improvement (cai; cai-var.yml is CACLA+Var).
# rl-zoo3's hyperparameter format; tuned values are marked, the rest are untuned defaults (see docs/benchmarks.md).

ThesisTracking-v0:
  # The actor's half tuned: study thesis__cai__ThesisTracking-v0 (benchmarks/studies/thesis/cai__ThesisTracking-v0.log),
  # trial 34 of 72, tuning seed 100, values to 4 digits: exploration_std, actor_learning_rate.
  # Chosen by validation: the top trials trained again on tuning seeds 101 102 103 104 105 106 107 108 109 110 111 112, the best mean
  # (the top trial on seed 100 alone: 57); python -m benchmarks.tune --validate 4 --validation-seeds 101 102 103 104 105 106 107 108 109 110 111 112 --mode thesis --algos cai --tasks ThesisTracking-v0
  # Command: python -m benchmarks.tune --mode thesis --algos cai --tasks ThesisTracking-v0 --trials 72
  # The critic's half (gamma, learning_rate, reward_scale, ReLU units) is thesis-mode ADHDP's tracking entry
  # (study thesis__adhdp__ThesisTracking-v0, trial 22; adhdp.yml), outside CAI's space (a constant critic rate
  # beside a decaying actor rate). On tuning seeds 101-112 it scores -0.246 +- 0.009 against trial 34's
  # own critic settings' -0.263 +- 0.027, better on 9 of 12 (experiments/cai-tracking.md);
  # python -m benchmarks.learning --methods CAI --tasks ThesisTracking-v0 --seeds 12 --first-seed 101 --jobs 2
  # --set gamma=0.9322 learning_rate=0.09674 reward_scale=0.1093 policy_kwargs='"dict(net_arch=[64], activation_fn=nn.ReLU)"'
  # --out experiments/results/cai-tracking-relu.jsonl (and the same without --set, the file before).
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
  improve_toward: sampled  # added to trial 34 (of 48) on tuning seeds 100-108: -0.258 against -0.291 (experiments/cai-tracking.md)
  policy_kwargs: "dict(net_arch=[64], activation_fn=nn.ReLU)"

ThesisTrackingObstacle-v0:
  # Tuned: study thesis__cai__ThesisTrackingObstacle-v0 (benchmarks/studies/thesis-sigma-schedule/cai__ThesisTrackingObstacle-v0.log),
  # trial 45 of 49, tuning seed 100, values to 4 digits.
  # Chosen by validation: the top trials trained again on tuning seeds 101 102 103 104 105 106, the best mean
  # (the top trial on seed 100 alone: 47); python -m benchmarks.tune --validate 5 --validation-seeds 101 102 103 104 105 106 --mode thesis --folder thesis-sigma-schedule --pruner none --algos cai --tasks ThesisTrackingObstacle-v0
  # Command: python -m benchmarks.tune --mode thesis --folder thesis-sigma-schedule --pruner none --algos cai --tasks ThesisTrackingObstacle-v0 --trials 48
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
  # Study thesis__cai__ThesisCartPole-v0 (benchmarks/studies/thesis/cai__ThesisCartPole-v0.log): its best trial of 26
  # (trial 3, tuning seed 100) is these settings, queued first; kept as they are.
  # Command: python -m benchmarks.tune --mode thesis --algos cai --tasks ThesisCartPole-v0 --trials 24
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
