# SB3's DDPG with Gaussian action noise N(0, 0.1²) (N(0, 0.5²) on MountainCarContinuous), the network size of
# the thesis methods' replay mode; rl-zoo3's format (works with `python -m rl_zoo3.train --conf-file`).

ThesisTracking-v0:
  policy: MlpPolicy
  n_timesteps: 100000
  gamma: 0.95
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"

ThesisTrackingObstacle-v0:
  policy: MlpPolicy
  n_timesteps: 100000
  gamma: 0.95
  learning_rate: 0.001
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
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"
  env_kwargs:
    reward_mode: survival  # +1 a step: the zoo's evaluations (and Optuna) then see balanced steps

Pendulum-v1:
  policy: MlpPolicy
  n_timesteps: 50000
  gamma: 0.98
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"

MountainCarContinuous-v0:
  policy: MlpPolicy
  n_timesteps: 100000
  gamma: 0.99
  learning_rate: 0.001
  buffer_size: 100000
  batch_size: 64
  learning_starts: 1000
  noise_type: normal
  noise_std: 0.5
  policy_kwargs: "dict(net_arch=[64, 64])"
