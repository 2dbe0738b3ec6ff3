# HPPO hyperparameters, rl-baselines3-zoo format: env id -> settings (keys as in hpg.yml).
# Budgets are the thesis's in episodes (Table 4.1, batch size 2 x its batches), split into batches of this batch size:
#   BitFlipping8 4000 episodes, BitFlipping16 30000, EmptyRoom 4400, FourRooms 20000; 101 greedy evaluations.

common: &common
  policy: MultiInputPolicy
  policy_kwargs: >-
    dict(net_arch=[256, 256], activation_fn=nn.ReLU, weight_init='default',
    init_std=0.01, critic_init_std=None, time_scale=1.0, relative_goal=True, raw_goal=False,
    probability_floor=0.0, log_std_init=0.0, state_dependent_std=False, squash_output=False,
    normalize_observations=False)
  n_eval_episodes: 256
  learning_rate: !!float 3e-4
  n_epochs: 4
  n_minibatches: 4
  clip_range: 0.2
  target_kl: null
  ent_coef: 0.0
  normalize_advantage: true
  max_grad_norm: 0.5
  baseline: true
  critic_learning_rate: !!float 1e-3
  gamma: 0.9
  gae_lambda: 0.95
  max_active_goals: null
  n_batch_goals: 16
  goal_selection: uniform
  pursued_goal_weight: 1.0
  importance_weights: true
  value_replay: 0
  exploration_epsilon: 0.0
  reward_offset: auto

sb3_hindsight/BitFlipping8-v0:
  <<: *common
  batch_size: 20
  n_batches: 200
  eval_freq: 2

sb3_hindsight/BitFlipping16-v0:
  <<: *common
  batch_size: 20
  n_batches: 1500
  eval_freq: 15

sb3_hindsight/EmptyRoom-v0:
  <<: *common
  batch_size: 22
  n_batches: 200
  eval_freq: 2

sb3_hindsight/FourRooms-v0:
  <<: *common
  batch_size: 20
  n_batches: 1000
  eval_freq: 10

# --- Continuous actions (gymnasium-robotics, SB3's continuous BitFlippingEnv): Gaussian policies --------------------
# Budgets are env steps (benchmarks/studies/continuous/goal_reach.py trains to its --eval-at counts); n_batches is the
# CLI's at the same steps. Settings: benchmarks/studies/continuous/README.md.
continuous: &continuous
  <<: *common
  policy_kwargs: >-
    dict(net_arch=[256, 256], activation_fn=nn.ReLU, weight_init='default', init_std=0.01, critic_init_std=None,
    time_scale=1.0, relative_goal=True, raw_goal=False, probability_floor=0.0, log_std_init=0.0,
    state_dependent_std=False, squash_output=False, normalize_observations=True)
  n_eval_episodes: 100
  batch_size: 4
  max_active_goals: 4

FetchReach-v4:
  <<: *continuous
  n_batches: 100
  eval_freq: 5

# PointMaze (300-step episodes): more reuse of each small batch (search: benchmarks/studies/continuous/README.md)
PointMaze_UMaze-v3: &pointmaze
  <<: *continuous
  batch_size: 2
  n_epochs: 10
  n_minibatches: 8
  learning_rate: !!float 1e-3
  gamma: 0.95
  n_batches: 84
  eval_freq: 4

# 600-step episodes: 100k env steps
PointMaze_Medium-v3:
  <<: *pointmaze
  n_batches: 84
  eval_freq: 4

sb3_hindsight/SB3BitFlippingContinuous-v0:
  <<: *continuous
  n_batches: 625
  eval_freq: 25

# 500k env steps (2500 batches of 4 episodes), 21 evaluations, as hpg.yml's
FetchPush-v4:
  <<: *continuous
  n_batches: 2500
  eval_freq: 125
