# The as-ran protocol (benchmarks.protocols; docs/benchmarks.md).
# Interpolating Actors (3.4.3) with delayed actor updates, eq. 3.7, 3 points per action dimension, f = exp.
# Thesis mode (one plain-SGD update a step from that step's transition, no replay, no target network),
# one-step targets, constant rates, σ = 0.1 fixed or ε decaying exponentially from 1 to 0.01 over the run
# (the run's exploration is the protocol's), one hidden layer of 64 tanh units, the tasks' own rewards.
# The rates and reward_scale below are the grid's starting point: every run sets them from its grid point.
# gamma (0.9 on the tracking tasks, 0.99 on the cart pole) is the protocol's choice, the same for every row:
# the copy of the thesis that we have does not give it.

ThesisTracking-v0:
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  n_steps: 1
  gamma: 0.9
  exploration_std: 0.1
  exploration_initial_eps: 1.0
  exploration_final_eps: 0.01
  exploration_fraction: 1.0
  actor_rule: normalized
  actor_update_probability: delayed
  learning_rate: 0.01
  actor_learning_rate: 0.01
  reward_scale: 1.0
  policy_kwargs: "dict(net_arch=[64], interpolation_points=3, weight_function='exp')"

ThesisTrackingObstacle-v0:
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  n_steps: 1
  gamma: 0.9
  exploration_std: 0.1
  exploration_initial_eps: 1.0
  exploration_final_eps: 0.01
  exploration_fraction: 1.0
  actor_rule: normalized
  actor_update_probability: delayed
  learning_rate: 0.01
  actor_learning_rate: 0.01
  reward_scale: 1.0
  policy_kwargs: "dict(net_arch=[64], interpolation_points=3, weight_function='exp')"

ThesisCartPole-v0:
  policy: MlpPolicy
  online: true
  learning_starts: 0
  tau: null
  n_timesteps: 100000
  n_steps: 1
  gamma: 0.99
  exploration_std: 0.1
  exploration_initial_eps: 1.0
  exploration_final_eps: 0.01
  exploration_fraction: 1.0
  actor_rule: normalized
  actor_update_probability: delayed
  learning_rate: 0.01
  actor_learning_rate: 0.01
  reward_scale: 1.0
  policy_kwargs: "dict(net_arch=[64], interpolation_points=3, weight_function='exp')"
