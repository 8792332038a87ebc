# Replay mode (SB3's replay buffer, Adam, Polyak targets): Wire Fitting (wf). Untuned defaults; rl-zoo3's format. Every entry pins one-step targets (n_steps: 1), the suite's setting.

ThesisTracking-v0:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.8
  exploration_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64], n_wires=9)"

ThesisTrackingObstacle-v0:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.8
  exploration_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64], n_wires=9)"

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
  policy_kwargs: "dict(net_arch=[64, 64], n_wires=9)"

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
  policy_kwargs: "dict(net_arch=[64, 64], n_wires=9)"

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
  policy_kwargs: "dict(net_arch=[64, 64], n_wires=9)"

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
  policy_kwargs: "dict(net_arch=[64, 64], n_wires=9)"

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
  policy_kwargs: "dict(net_arch=[64, 64], n_wires=9)"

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
  policy_kwargs: "dict(net_arch=[64, 64], n_wires=9)"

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
  policy_kwargs: "dict(net_arch=[64, 64], n_wires=9)"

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
  policy_kwargs: "dict(net_arch=[64, 64], n_wires=9)"
