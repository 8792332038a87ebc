# Replay mode (SB3's replay buffer, Adam, Polyak targets): ADHDP delayed (adhdp-delayed). Untuned defaults; rl-zoo3's format. Every entry pins one-step targets (n_steps: 1), the suite's setting.

ThesisTracking-v0:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.95
  exploration_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"  # ReLU hidden units: the ladder (experiments/adhdp-ladder.md), tracking

ThesisTrackingObstacle-v0:
  policy: MlpPolicy
  n_steps: 1  # one-step targets, as the other methods and DDPG here (the plain constructor takes 3)
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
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
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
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
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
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
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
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
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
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
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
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
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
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
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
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
  actor_update_probability: delayed  # the thesis's delayed actor updates, 1 - p(t)
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  tau: 0.005
  n_timesteps: 100000
  gamma: 0.99
  exploration_std: 0.2
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"  # ReLU hidden units: the ladder (experiments/adhdp-ladder.md), tracking
