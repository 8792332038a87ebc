# The as-ran protocol (benchmarks.protocols; docs/benchmarks.md).
# Critic Actor Improvement with the TD error's running variance (CACLA+Var): ceil(δ / std) actor updates
# when δ > 0, β_v = 0.001.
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
  improve_toward: executed
  variance: true
  variance_rate: 0.001
  learning_rate: 0.01
  actor_learning_rate: 0.01
  reward_scale: 1.0
  policy_kwargs: "dict(net_arch=[64])"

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
  improve_toward: executed
  variance: true
  variance_rate: 0.001
  learning_rate: 0.01
  actor_learning_rate: 0.01
  reward_scale: 1.0
  policy_kwargs: "dict(net_arch=[64])"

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
  improve_toward: executed
  variance: true
  variance_rate: 0.001
  learning_rate: 0.01
  actor_learning_rate: 0.01
  reward_scale: 1.0
  policy_kwargs: "dict(net_arch=[64])"
