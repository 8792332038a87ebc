# Replay mode (SB3's replay buffer, Adam, Polyak targets): ADHDP (adhdp; adhdp-delayed.yml is the delayed version). The tracking entry is tuned (marked), the others untuned defaults; rl-zoo3's format. Every entry pins one-step targets (n_steps: 1), the suite's setting.

ThesisTracking-v0:
  # Tuned: trial 13 of 16 of study replay__adhdp__ThesisTracking-v0 (benchmarks/studies/replay/adhdp__ThesisTracking-v0.log.gz), values to 4 digits, chosen on tuning seeds 101-103; experiments/adhdp-ladder.md
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: lin_0.002165
  buffer_size: 100000
  batch_size: 256
  learning_starts: 1000
  tau: 0.01656
  n_timesteps: 100000
  gamma: 0.8733
  exploration_std: 0.0654
  actor_learning_rate: lin_2.964e-05
  reward_scale: 0.3074
  policy_kwargs: "dict(net_arch=[256, 256], activation_fn=nn.ReLU)"

ThesisTrackingObstacle-v0:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.95
  exploration_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"  # ReLU hidden units: the ladder (experiments/adhdp-ladder.md), tracking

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
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"  # ReLU hidden units: the ladder (experiments/adhdp-ladder.md), tracking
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
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"  # ReLU hidden units: the ladder (experiments/adhdp-ladder.md), tracking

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
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"  # ReLU hidden units: the ladder (experiments/adhdp-ladder.md), tracking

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
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"  # ReLU hidden units: the ladder (experiments/adhdp-ladder.md), tracking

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
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"  # ReLU hidden units: the ladder (experiments/adhdp-ladder.md), tracking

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
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"  # ReLU hidden units: the ladder (experiments/adhdp-ladder.md), tracking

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
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"  # ReLU hidden units: the ladder (experiments/adhdp-ladder.md), tracking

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
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"  # ReLU hidden units: the ladder (experiments/adhdp-ladder.md), tracking
