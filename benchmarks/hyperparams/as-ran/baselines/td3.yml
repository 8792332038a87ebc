# The as-ran protocol (benchmarks.protocols; docs/benchmarks.md): SB3's TD3 with Gaussian action noise
# N(0, 0.1²), two hidden layers of 64 units, a replay buffer of 100,000, minibatches of 64, 1,000 random steps
# first, the tasks' own rewards and the protocol's gamma (as the thesis rows). learning_rate and tau are the
# grid's starting point: every run sets them from its grid point.

ThesisTracking-v0:
  policy: MlpPolicy
  n_timesteps: 100000
  gamma: 0.9
  learning_rate: 0.001
  tau: 0.005
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"

ThesisTrackingObstacle-v0:
  policy: MlpPolicy
  n_timesteps: 100000
  gamma: 0.9
  learning_rate: 0.001
  tau: 0.005
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"

ThesisCartPole-v0:
  policy: MlpPolicy
  n_timesteps: 100000
  gamma: 0.99
  learning_rate: 0.001
  tau: 0.005
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"
