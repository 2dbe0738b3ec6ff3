# GCPG hyperparameters (thesis section 4.2, Table 4.1), rl-baselines3-zoo format: env id -> settings.
# GCPG+B is GCPG with a value baseline: --hyperparams baseline=True (tune baseline_learning_rate too).
#
# Keys:
#   "<env id>"        batch size 2, definitive runs (the default entry)
#   "<env id>-bs16"   batch size 16, definitive runs; picked by `--batch-size 16` (or `--variant bs16`)
#   "<env id>-<name>" any further variant, picked by `--variant <name>`
# Protocol keys (not model arguments; sb3-hindsight and sb3_hindsight.experiments.zoo turn them into callbacks):
#   n_batches        training batches (one batch = batch_size whole episodes, then one update)
#   eval_freq        training batches between greedy evaluations (plus one before training: 101 points)
#   n_eval_episodes  greedy episodes per evaluation
# Everything else is a constructor argument of the algorithm (policy_kwargs evaluated as in rl-zoo).
# max_active_goals: 8 as in the thesis tables; null uses every achieved goal (the original code's setting).
# Learning rates: our searches (benchmarks/results/search/, subsets of R1, 3 seeds): bit flipping 8's for both bit
#   flipping envs, empty room's (1e-4; GCPG+B: baseline_learning_rate=1e-5) for both grid worlds, and 1e-3 at batch
#   size 16 -- see benchmarks/results/RESULTS.md.
#   (search: --grid learning_rate=R1 baseline_learning_rate=R1, 10 runs; R1 = {1,5} x 10^-{2,3,4,5}).
# Hyperparameter-search budgets (thesis Table 4.1; pass --n-batches/--eval-freq):
#   BitFlipping8  bs2: 4000 batches / eval every 40   bs16: 1400 / 14
#   BitFlipping16 bs2: 4000 / 40                       bs16: 1000 / 10
#   EmptyRoom     bs2: 2500 / 25                       bs16:  800 / 8
#   FourRooms     bs2: 10000 / 100                     bs16: 3500 / 35
# Runs: 10 for the search, 20 for definitive results.

common: &common
  policy: MultiInputPolicy
  policy_kwargs: >-
    dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal',
    init_std=0.01, critic_init_std=None, time_scale=1.0, relative_goal=False, raw_goal=True,
    probability_floor=0.0, log_std_init=0.0, state_dependent_std=False, squash_output=False,
    normalize_observations=False)
  n_eval_episodes: 256
  learning_rate: !!float 5e-4
  baseline: false
  baseline_learning_rate: !!float 1e-4
  reward_offset: auto
  gamma: 1.0

sb3_hindsight/BitFlipping8-v0: &bitflip8
  <<: *common
  batch_size: 2
  n_batches: 2000
  eval_freq: 20

sb3_hindsight/BitFlipping8-v0-bs16:
  <<: *bitflip8
  batch_size: 16
  n_batches: 1400
  eval_freq: 14

sb3_hindsight/BitFlipping16-v0: &bitflip16
  <<: *common
  batch_size: 2
  n_batches: 15000
  eval_freq: 150

sb3_hindsight/BitFlipping16-v0-bs16:
  <<: *bitflip16
  batch_size: 16
  n_batches: 1000
  eval_freq: 10

sb3_hindsight/EmptyRoom-v0: &empty
  <<: *common
  batch_size: 2
  learning_rate: !!float 1e-4
  n_batches: 2200
  eval_freq: 22

sb3_hindsight/EmptyRoom-v0-bs16:
  <<: *empty
  batch_size: 16
  learning_rate: !!float 1e-3
  n_batches: 200
  eval_freq: 2

sb3_hindsight/FourRooms-v0: &fourrooms
  <<: *common
  batch_size: 2
  learning_rate: !!float 1e-4
  n_batches: 10000
  eval_freq: 100

sb3_hindsight/FourRooms-v0-bs16:
  <<: *fourrooms
  batch_size: 16
  learning_rate: !!float 1e-3
  n_batches: 1700
  eval_freq: 17

# --- FetchPush and Ms. Pac-man (thesis Table 4.2) ----------------------------------------------------------------
# Definitive budgets below: 40000 batches / eval every 400 (bs2), 12500 / 125 (bs16); 10 runs per setting.
# Hyperparameter-search budgets (thesis Table 4.2; pass --n-batches/--eval-freq, 5 runs per setting):
#   Ms. Pac-man  bs2: 40000 batches / eval every 800   bs16: 12000 / 120
#   FetchPush    bs2: 40000 / 800                      bs16: 15000 / 300
# The thesis searched the policy learning rate over R2 = {1, 2.5, 5, 7.5, 10} x 10^-5 (--grid learning_rate=R2);
# 5e-5 (a value of R2) is a starting point, to be replaced by the search's result.
# At FetchPush bs16, HPG at 5e-5 has not learned by batch 2250; at 1e-4 it learns from about batch 1000 (RESULTS.md).
# Evaluation: 240 greedy episodes for Ms. Pac-man, 512 for FetchPush. max_active_goals (8 at bs2, 3 at bs16 in the
# thesis table) is left out: GCPG uses only the goal each episode pursued.
# The thesis ran no value baseline on these two envs (baseline=True uses the default baseline_learning_rate).
# Networks (thesis 4.2.3), Glorot initialisation:
#   Ms. Pac-man: CnnPolicy (conv 32@8x8/4, 64@4x4/2, 64@3x3/1, goal joined, 3 dense layers of 256 tanh units;
#                net_arch=[] adds no further layer)
#   FetchPush:   MultiInputPolicy, 3 hidden layers of 256 tanh units
sb3_hindsight/MsPacmanGoal-v0: &mspacman
  policy: CnnPolicy
  policy_kwargs: >-
    dict(net_arch=[], weight_init='glorot',
    init_std=0.01, critic_init_std=None, time_scale=1.0, relative_goal=False, raw_goal=True,
    probability_floor=0.0, log_std_init=0.0, state_dependent_std=False, squash_output=False,
    normalize_observations=False)
  batch_size: 2
  n_batches: 40000
  eval_freq: 400
  n_eval_episodes: 240
  learning_rate: !!float 5e-5
  baseline: false
  reward_offset: auto
  gamma: 1.0

sb3_hindsight/MsPacmanGoal-v0-bs16:
  <<: *mspacman
  batch_size: 16
  n_batches: 12500
  eval_freq: 125

sb3_hindsight/FetchPushDiscrete-v0: &fetchpush
  policy: MultiInputPolicy
  policy_kwargs: >-
    dict(net_arch=[256, 256, 256], activation_fn=nn.Tanh, weight_init='glorot',
    init_std=0.01, critic_init_std=None, time_scale=1.0, relative_goal=False, raw_goal=True,
    probability_floor=0.0, log_std_init=0.0, state_dependent_std=False, squash_output=False,
    normalize_observations=False)
  batch_size: 2
  n_batches: 40000
  eval_freq: 400
  n_eval_episodes: 512
  learning_rate: !!float 5e-5
  baseline: false
  reward_offset: auto
  gamma: 1.0

sb3_hindsight/FetchPushDiscrete-v0-bs16:
  <<: *fetchpush
  batch_size: 16
  n_batches: 12500
  eval_freq: 125
