# HAHC hyperparameters (thesis sections 3.4 and 4.5, Table 4.1), rl-baselines3-zoo format: env id -> settings.
# critic: "mc" (weighted per-decision Monte-Carlo, HAHC_MC) or "expected_sarsa" (bootstrapped Q, HAHC_B).
# The thesis searched the critic learning rate over R3 = {1,5} x 10^-{2..7}: --grid critic_learning_rate=R3.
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
#   flipping 16 and the grid worlds HAHC learns sooner with it and scores higher (on empty room by 0.35):
#   benchmarks/results/search/{bitflip16,emptyroom,fourrooms}-allgoals).
# Learning rates: bit flipping 8's search (benchmarks/results/search/bitflip8, 3 seeds): see critic_learning_rate
#   below; bit flipping 16 has a search of its own (below); the grid worlds: see RESULTS.md.
#   (search: --grid learning_rate=R1 critic_learning_rate=R3, 10 runs; R1 = {1,5} x 10^-{2,3,4,5}, R3 = {1,5} x 10^-{2..7}).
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
  critic: mc
  # The low end of R3. Bit flipping 8's search selected learning_rate 1e-3 with critic 1e-7 (critic="mc") or 1e-6
  # (critic="expected_sarsa"); the grid worlds ran at 5e-4 / 1e-7, not searched (benchmarks/results/RESULTS.md).
  critic_learning_rate: !!float 1e-7
  max_active_goals: 8
  critic_steps: 1
  correct_first_action: false
  weighted_critic_targets: true
  # the thesis's rules: V = 0 after every episode's last state; a goal set of achieved goals only
  bootstrap_cut_short: false
  include_pursued_goals: false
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
  # Our search on 16 bits (critic="mc" and "expected_sarsa", with the probability floor): a slower actor than on 8 bits.
  # weighted_critic_targets: false (ordinary importance sampling) makes a critic rate of 1e-6 harmless (6.22 against
  # 4.41 with the weighted targets) but no better than this setting.
  learning_rate: !!float 1e-4
  critic_learning_rate: !!float 1e-7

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

sb3_hindsight/FourRooms-v0-bs16:
  <<: *fourrooms
  batch_size: 16
  n_batches: 1700
  eval_freq: 17
