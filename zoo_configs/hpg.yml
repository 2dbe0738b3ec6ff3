# HPG hyperparameters (thesis section 4.2, Table 4.1), rl-baselines3-zoo format: env id -> settings.
# HPG+B is HPG with a value baseline: --hyperparams baseline=True (tune baseline_learning_rate too).
# With a baseline or critic, add the original HPG code's probability floor, log(pi + 1e-12) in the update:
#   --hyperparams policy_kwargs="dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal',
#   probability_floor=1e-12)" (reproduces the thesis's HPG+B and HAC; benchmarks/results/RESULTS.md). Not the
#   default here, so that the committed runs of these entries stay reproducible from their commands.
# The ablation of thesis 4.3.6 (no importance weights): --hyperparams importance_weights=False --label HPG-noIS.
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
# max_active_goals: 8 as in the thesis tables; null uses every achieved goal (the original code's setting; on bit
#   flipping 16 and four rooms HPG learns sooner with it and scores higher, on empty room about the same:
#   benchmarks/results/search/{bitflip16,emptyroom,fourrooms}-allgoals).
# Learning rates: our search on bit flipping 8 (benchmarks/results/search/, a subset of R1, 3 seeds), reused for
#   bit flipping 16 and empty room (where empty room's own search confirmed it); four rooms has its own search
#   (1e-4; 1e-3 stays for HPG+B with the floor at batch size 2 and for HPG at batch size 16). HPG+B with the floor
#   at batch size 16 does better at 5e-4 on bit flipping 8 and 1e-4 on four rooms, and at batch size 2 on bit
#   flipping 16 at 5e-4 with baseline_learning_rate 1e-4: pass them -- see benchmarks/results/RESULTS.md.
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
  learning_rate: !!float 1e-3
  baseline: false
  baseline_learning_rate: !!float 1e-5
  max_active_goals: 8
  weighted: true
  per_decision: true
  importance_weights: true
  pursued_goal_weight: 0.0
  gamma: 1.0
  reward_offset: auto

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
  n_batches: 2200
  eval_freq: 22

sb3_hindsight/EmptyRoom-v0-bs16:
  <<: *empty
  batch_size: 16
  n_batches: 200
  eval_freq: 2

sb3_hindsight/FourRooms-v0: &fourrooms
  <<: *common
  batch_size: 2
  n_batches: 10000
  eval_freq: 100
  learning_rate: !!float 1e-4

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
# Evaluation: 240 greedy episodes for Ms. Pac-man, 512 for FetchPush. Active goals: 8 (bs2), 3 (bs16).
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
  max_active_goals: 8
  weighted: true
  per_decision: true
  importance_weights: true
  pursued_goal_weight: 0.0
  gamma: 1.0
  reward_offset: auto

sb3_hindsight/MsPacmanGoal-v0-bs16:
  <<: *mspacman
  batch_size: 16
  n_batches: 12500
  eval_freq: 125
  max_active_goals: 3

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
  max_active_goals: 8
  weighted: true
  per_decision: true
  importance_weights: true
  pursued_goal_weight: 0.0
  gamma: 1.0
  reward_offset: auto

sb3_hindsight/FetchPushDiscrete-v0-bs16:
  <<: *fetchpush
  batch_size: 16
  n_batches: 12500
  eval_freq: 125
  max_active_goals: 3

# --- Continuous actions (gymnasium-robotics, SB3's continuous BitFlippingEnv): Gaussian policies --------------------
# Budgets are env steps (the benchmark benchmarks/studies/continuous/goal_reach.py trains to its --eval-at counts);
# n_batches here is the CLI's, at the same steps. Settings: benchmarks/studies/continuous/README.md.
continuous: &continuous
  <<: *common
  policy_kwargs: >-
    dict(net_arch=[256, 256], activation_fn=nn.ReLU, weight_init='default', init_std=0.01, critic_init_std=None,
    time_scale=1.0, relative_goal=True, raw_goal=False, probability_floor=0.0, log_std_init=0.0,
    state_dependent_std=False, squash_output=False, normalize_observations=True)
  n_eval_episodes: 100
  learning_rate: !!float 3e-4
  batch_size: 4
  max_active_goals: 4
  pursued_goal_weight: 1.0
  gamma: 0.9

FetchReach-v4:
  <<: *continuous
  n_batches: 100
  eval_freq: 5

PointMaze_UMaze-v3:
  <<: *continuous
  n_batches: 42
  eval_freq: 2

PointMaze_Medium-v3:
  <<: *continuous
  n_batches: 42
  eval_freq: 2

sb3_hindsight/SB3BitFlippingContinuous-v0:
  <<: *continuous
  n_batches: 625
  eval_freq: 25

# 500k env steps (2500 batches of 4 episodes), 21 evaluations: the budget a 2-core CPU allows in well under an hour;
# a GPU machine's full run doubles n_batches (1M steps, HTRPO's budget), see benchmarks/studies/continuous/README.md.
FetchPush-v4:
  <<: *continuous
  n_batches: 2500
  eval_freq: 125
