# TQC on the standard tasks with rl-zoo3's published hyperparameters: each entry is rl-zoo3 2.9.2's
# hyperparams/tqc.yml entry named in its comment (the zoo has none for the MuJoCo v5 tasks: their v4
# entry, or the file's `default` where it has no MuJoCo one). tests/test_configs.py checks each against the
# installed rl-zoo3. The benchmark's standard suite runs them at its own budget (benchmarks.configs.SUITES).

Pendulum-v1:  # rl-zoo3: Pendulum-v1
  n_timesteps: 20000
  policy: MlpPolicy
  learning_rate: 0.001

MountainCarContinuous-v0:  # rl-zoo3: MountainCarContinuous-v0
  n_timesteps: 50000
  policy: MlpPolicy
  learning_rate: 0.0003
  buffer_size: 50000
  batch_size: 512
  ent_coef: 0.1
  train_freq: 32
  gradient_steps: 32
  gamma: 0.9999
  tau: 0.01
  learning_starts: 0
  use_sde: true
  policy_kwargs: "dict(log_std_init=-3.67, net_arch=[64, 64], use_expln=True)"

LunarLanderContinuous-v3:  # rl-zoo3: LunarLanderContinuous-v3
  n_timesteps: 500000
  policy: MlpPolicy
  learning_rate: lin_7.3e-4
  buffer_size: 1000000
  batch_size: 256
  ent_coef: auto
  gamma: 0.99
  tau: 0.01
  train_freq: 1
  gradient_steps: 1
  learning_starts: 10000
  policy_kwargs: "dict(net_arch=[400, 300])"

InvertedPendulum-v5:  # rl-zoo3: default
  n_timesteps: 1000000
  policy: MlpPolicy

InvertedDoublePendulum-v5:  # rl-zoo3: default
  n_timesteps: 1000000
  policy: MlpPolicy

Hopper-v5:  # rl-zoo3: Hopper-v4
  n_timesteps: 1000000
  policy: MlpPolicy
  learning_starts: 10000
  top_quantiles_to_drop_per_net: 5

HalfCheetah-v5:  # rl-zoo3: HalfCheetah-v4
  n_timesteps: 1000000
  policy: MlpPolicy
  learning_starts: 10000
