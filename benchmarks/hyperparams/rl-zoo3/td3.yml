# TD3 on the standard tasks with rl-zoo3's published hyperparameters: each entry is rl-zoo3 2.9.2's
# hyperparams/td3.yml entry named in its comment (the zoo has none for the MuJoCo v5 tasks: their v4
# entry, or the file's `default` where it has no MuJoCo one). tests/test_configs.py checks each against the
# installed rl-zoo3. The benchmark's standard suite runs them at its own budget (benchmarks.configs.SUITES).

Pendulum-v1:  # rl-zoo3: Pendulum-v1
  n_timesteps: 20000
  policy: MlpPolicy
  gamma: 0.98
  buffer_size: 200000
  learning_starts: 10000
  noise_type: normal
  noise_std: 0.1
  gradient_steps: 1
  train_freq: 1
  learning_rate: 0.001
  policy_kwargs: "dict(net_arch=[400, 300])"

MountainCarContinuous-v0:  # rl-zoo3: MountainCarContinuous-v0
  n_timesteps: 300000
  policy: MlpPolicy
  noise_type: ornstein-uhlenbeck
  noise_std: 0.5
  gradient_steps: 1
  train_freq: 1
  learning_rate: 0.001
  batch_size: 256
  policy_kwargs: "dict(net_arch=[400, 300])"

LunarLanderContinuous-v3:  # rl-zoo3: LunarLanderContinuous-v3
  n_timesteps: 300000
  policy: MlpPolicy
  gamma: 0.98
  buffer_size: 200000
  learning_starts: 10000
  noise_type: normal
  noise_std: 0.1
  gradient_steps: 1
  train_freq: 1
  learning_rate: 0.001
  policy_kwargs: "dict(net_arch=[400, 300])"

InvertedPendulum-v5:  # rl-zoo3: default
  n_timesteps: 1000000
  policy: MlpPolicy
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1

InvertedDoublePendulum-v5:  # rl-zoo3: default
  n_timesteps: 1000000
  policy: MlpPolicy
  train_freq: 1
  gradient_steps: 1
  noise_type: normal
  noise_std: 0.1

Hopper-v5:  # rl-zoo3: Hopper-v4
  n_timesteps: 1000000
  policy: MlpPolicy
  learning_starts: 10000
  noise_type: normal
  noise_std: 0.1
  train_freq: 1
  gradient_steps: 1
  learning_rate: 0.001
  batch_size: 256
  policy_kwargs: "dict(net_arch=[400, 300])"

HalfCheetah-v5:  # rl-zoo3: HalfCheetah-v4
  n_timesteps: 1000000
  policy: MlpPolicy
  learning_starts: 10000
  noise_type: normal
  noise_std: 0.1
  train_freq: 1
  gradient_steps: 1
  learning_rate: 0.001
  batch_size: 256
  policy_kwargs: "dict(net_arch=[400, 300])"
