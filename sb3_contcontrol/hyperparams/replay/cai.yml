# Replay mode (SB3's replay buffer, Adam, Polyak targets): Critic Actor Improvement (cai; cai-var.yml is CACLA+Var). The tracking and obstacle entries are tuned (marked), the others untuned defaults; rl-zoo3's format. Every entry pins one-step targets (n_steps: 1), the suite's setting.

ThesisTracking-v0:
  # Tuned: trial 15 of 16 of study replay__cai__ThesisTracking-v0 (benchmarks/studies/replay/cai__ThesisTracking-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-103; experiments/cai-tracking.md
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: lin_0.002179
  buffer_size: 100000
  batch_size: 128
  learning_starts: 1000
  tau: 0.001492
  n_timesteps: 100000
  gamma: 0.925
  exploration_std: 0.2491
  actor_learning_rate: lin_4.64e-05
  reward_scale: 4.338
  improve_toward: sampled
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"

ThesisTrackingObstacle-v0:
  # Tuned: trial 15 of 16 of study replay__cai__ThesisTrackingObstacle-v0 (benchmarks/studies/replay/cai__ThesisTrackingObstacle-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-103; experiments/cai-obstacle.md
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: lin_0.001629
  buffer_size: 100000
  batch_size: 128
  learning_starts: 1000
  tau: 0.0013
  n_timesteps: 100000
  gamma: 0.8754
  exploration_std: 0.2622
  actor_learning_rate: lin_0.001  # in place of trial 15's, chosen on tuning seeds 101-106 (experiments/cai-obstacle.md)
  reward_scale: 2.005
  improve_toward: sampled
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"

ThesisCartPole-v0:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.3
  policy_kwargs: "dict(net_arch=[64, 64])"
  env_kwargs:
    reward_mode: survival  # +1 a step: the zoo's evaluations (and Optuna) then see balanced steps

Pendulum-v1:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 50000
  gamma: 0.95
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64])"

MountainCarContinuous-v0:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.5
  policy_kwargs: "dict(net_arch=[64, 64])"

# The standard suite's tasks (benchmarks.configs.SUITES['standard']): Pendulum-v1's settings with
# gamma 0.99 and the suite's budget, untuned, the starting point of each task's study.
LunarLanderContinuous-v3:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64])"

InvertedPendulum-v5:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64])"

InvertedDoublePendulum-v5:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64])"

Hopper-v5:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64])"

HalfCheetah-v5:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64])"
