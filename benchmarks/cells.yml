# The reproduction of the thesis's tables and of the studies beside them, as data: every cell is one
# `sb3-hindsight sweep` (or, with `script:`, one analysis script's command), grouped in parts.
# Run: sb3-hindsight reproduce benchmarks/cells.yml [--only PART ...] [--dry-run] [--workers N]
# A part's `defaults` apply to each of its cells; a cell's own keys win. The keys are the sweep's options:
# algo, env, folder (-f), label, seed (first seed), runs, batch_size, n_batches, eval_freq, eval_episodes,
# hyperparams (NAME: VALUE) and grid (NAME: [V1, V2] or a thesis range R1/R2/R3).
# Every sweep skips its finished runs, so the file can be run again to resume; a dry run lists what is left
# (on the committed results: nothing, checked by tests/test_reproduce.py). To add seeds to a cell, raise its runs.
#
# Learning rates come from the searches (search_* parts; a subset of the thesis grid R1/R3, see
# benchmarks/results/RESULTS.md). Seeds: as many as CPU time allowed on a 2-core machine, marked in the tables;
# the thesis used 20 definitive runs per cell. A definitive cell whose setting a search ran starts after the
# search's seeds (seed 3 after a 3-seed search, 2 after a 2-seed one), so no definitive run repeats a search run
# (tests/test_seeds.py). Cells still short of their seeds (CPU time): bit flipping 16's cells after a 2-seed
# search (seeds 2-9, runs 8) and four rooms' HPG+B-floor at batch size 16 (seeds 2-10, runs 9).

policy_kwargs:
  # The original HPG code's probability floor, log(pi + 1e-12) (see RESULTS.md): the -floor labels
  floor: &floor dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal', probability_floor=1e-12)
  floor_time_scaled: &floor_time_scaled dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal', probability_floor=1e-12, time_scale=1/16)
  torch_init: &torch_init dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='default')

parts:

  # ---- learning-rate searches (subsets of the thesis grid R1; 3 seeds per setting; see RESULTS.md) ----
  # At the definitive budget (2000 batches; Table 4.1's search budget is 4000).
  # baseline_learning_rate=5e-4: the configs' default when these runs were made. Without a baseline it changes
  # nothing in training, but it is part of the runs' hash, so the command finds the committed runs.
  search_bitflip8:
    defaults: {env: sb3_hindsight/BitFlipping8-v0, folder: benchmarks/results/search/bitflip8, runs: 3}
    cells:
      - {algo: hpg, hyperparams: {baseline_learning_rate: 5e-4}, grid: {learning_rate: [5e-3, 1e-3, 5e-4]}}
      - {algo: gcpg, hyperparams: {baseline_learning_rate: 5e-4}, grid: {learning_rate: [5e-3, 1e-3, 5e-4, 1e-4, 5e-5]}}
      - {algo: hpg, hyperparams: {baseline: true, learning_rate: 1e-3}, grid: {baseline_learning_rate: [1e-3, 1e-4, 1e-5]}}
      - {algo: gcpg, hyperparams: {baseline: true}, grid: {learning_rate: [5e-3, 1e-3, 5e-4, 1e-4], baseline_learning_rate: [1e-3, 1e-4, 1e-5]}}

  # HAC and HAHC on bit flipping 8 (actor rate x critic rate; HAHC's critic rates from R3's low end up).
  # Ordinary importance sampling for the Monte-Carlo critic's targets (weighted_critic_targets=False), at 1e-3
  # (analysis commands on these runs: see the studies' READMEs under benchmarks/studies/)
  search_actor_critics:
    defaults: {env: sb3_hindsight/BitFlipping8-v0, folder: benchmarks/results/search/bitflip8, runs: 3}
    cells:
      - {algo: hac, hyperparams: {critic: mc}, grid: {learning_rate: [1e-3, 5e-4, 1e-4], critic_learning_rate: [1e-3, 1e-4, 1e-5, 1e-6, 1e-7]}}
      - {algo: hac, hyperparams: {critic: td}, grid: {learning_rate: [1e-3, 5e-4, 1e-4], critic_learning_rate: [1e-3, 1e-4, 1e-5, 1e-6, 1e-7]}}
      - {algo: hahc, hyperparams: {critic: mc}, grid: {learning_rate: [5e-3, 1e-3, 5e-4], critic_learning_rate: [1e-3, 1e-5, 1e-6, 1e-7]}}
      - {algo: hahc, hyperparams: {critic: expected_sarsa}, grid: {learning_rate: [5e-3, 1e-3, 5e-4], critic_learning_rate: [1e-3, 1e-5, 1e-6, 1e-7]}}
      - {algo: hahc, label: HAHC_MC-ordinary, hyperparams: {critic: mc, weighted_critic_targets: false, learning_rate: 1e-3}, grid: {critic_learning_rate: [1e-3, 1e-4, 1e-5, 1e-6]}}

  # Empty room: the rates of the variants with a value network of their own (bit flipping 8's do not transfer).
  # A baseline that never moves from its near-zero initial output: GCPG up to that output (see RESULTS.md).
  # HAHC_MC's critic rate above the definitive rows' 1e-7 (at their 5e-4), with the weighted and the ordinary targets
  # Every achieved goal (max_active_goals=None) instead of the thesis tables' 8 per episode, at the definitive rows'
  # settings, seeds 0-9 (an episode of 32 steps can achieve up to 32 goals)
  search_empty_room:
    defaults: {env: sb3_hindsight/EmptyRoom-v0}
    cells:
      - {folder: benchmarks/results/search/emptyroom, algo: hpg, runs: 3, grid: {learning_rate: [5e-3, 1e-3, 5e-4, 1e-4]}}
      - {folder: benchmarks/results/search/emptyroom, algo: gcpg, runs: 3, grid: {learning_rate: [1e-3, 5e-4, 1e-4, 5e-5]}}
      - {folder: benchmarks/results/search/emptyroom, algo: hpg, runs: 3, hyperparams: {baseline: true, learning_rate: 1e-3}, grid: {baseline_learning_rate: [1e-3, 1e-4, 1e-5, 1e-6]}}
      - {folder: benchmarks/results/search/emptyroom, algo: gcpg, runs: 3, hyperparams: {baseline: true}, grid: {learning_rate: [1e-3, 5e-4, 1e-4, 5e-5], baseline_learning_rate: [1e-3, 1e-4, 1e-5]}}
      - {folder: benchmarks/results/search/emptyroom, algo: gcpg, label: GCPG+B-frozen, runs: 3, hyperparams: {baseline: true, learning_rate: 5e-4, baseline_learning_rate: 0}}
      - {folder: benchmarks/results/search/emptyroom, algo: hac, runs: 3, hyperparams: {critic: mc}, grid: {learning_rate: [1e-3, 5e-4], critic_learning_rate: [1e-4, 1e-5, 1e-6]}}
      - {folder: benchmarks/results/search/emptyroom, algo: hac, runs: 3, hyperparams: {critic: td}, grid: {learning_rate: [1e-3, 5e-4], critic_learning_rate: [1e-4, 1e-5, 1e-6]}}
      - {folder: benchmarks/results/search/emptyroom, algo: hahc, runs: 3, hyperparams: {critic: mc, learning_rate: 5e-4}, grid: {critic_learning_rate: [1e-5, 1e-6]}}
      - {folder: benchmarks/results/search/emptyroom, algo: hahc, label: HAHC_MC-ordinary, runs: 3, hyperparams: {critic: mc, weighted_critic_targets: false, learning_rate: 5e-4}, grid: {critic_learning_rate: [1e-4, 1e-5, 1e-6]}}
      - {folder: benchmarks/results/search/emptyroom-allgoals, algo: hpg, label: HPG-allgoals, runs: 10, hyperparams: {learning_rate: 1e-3, max_active_goals: null}}
      - {folder: benchmarks/results/search/emptyroom-allgoals, algo: hahc, label: HAHC_MC-allgoals, runs: 10, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-7, max_active_goals: null}}
      - {folder: benchmarks/results/search/emptyroom-allgoals, algo: hahc, label: HAHC_B-allgoals, runs: 10, hyperparams: {critic: expected_sarsa, learning_rate: 5e-4, critic_learning_rate: 1e-7, max_active_goals: null}}
      - {folder: benchmarks/results/search/emptyroom-allgoals, algo: hac, label: HAC_MC-floor-allgoals, runs: 10, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 1e-3, critic_learning_rate: 1e-5, max_active_goals: null}}
      - {folder: benchmarks/results/search/emptyroom-allgoals, algo: hac, label: HAC_B-floor-allgoals, runs: 10, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 1e-3, critic_learning_rate: 1e-5, max_active_goals: null}}
      - {folder: benchmarks/results/search/emptyroom-allgoals, algo: hpg, label: HPG+B-floor-allgoals, runs: 10, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 1e-3, baseline_learning_rate: 1e-5, max_active_goals: null}}

  # HPG+B's policy rate: search_bitflip8 and search_empty_room fixed it at HPG's 1e-3 and searched the baseline's alone.
  search_hpgb_policy_rate:
    defaults: {runs: 3}
    cells:
      - {folder: benchmarks/results/search/bitflip8, algo: hpg, env: sb3_hindsight/BitFlipping8-v0, hyperparams: {baseline: true}, grid: {learning_rate: [5e-4, 1e-4], baseline_learning_rate: [1e-3, 1e-4, 1e-5]}}
      - {folder: benchmarks/results/search/emptyroom, algo: hpg, env: sb3_hindsight/EmptyRoom-v0, hyperparams: {baseline: true}, grid: {learning_rate: [5e-4, 1e-4], baseline_learning_rate: [1e-3, 1e-4, 1e-5]}}

  # Batch size 16, at the definitive budget (for bit flipping 8 Table 4.1's search budget is the same; elsewhere
  # it is a documented saving). Policy rates first; the baseline rates are searched at the selected policy rate.
  search_bs16:
    defaults: {runs: 3, batch_size: 16}
    cells:
      - {folder: benchmarks/results/search/bitflipping8-bs16, algo: hpg, env: sb3_hindsight/BitFlipping8-v0, grid: {learning_rate: [5e-3, 1e-3, 5e-4]}}
      - {folder: benchmarks/results/search/bitflipping8-bs16, algo: gcpg, env: sb3_hindsight/BitFlipping8-v0, grid: {learning_rate: [5e-3, 1e-3, 5e-4]}}
      - {folder: benchmarks/results/search/emptyroom-bs16, algo: hpg, env: sb3_hindsight/EmptyRoom-v0, grid: {learning_rate: [5e-3, 1e-3, 5e-4]}}
      - {folder: benchmarks/results/search/emptyroom-bs16, algo: gcpg, env: sb3_hindsight/EmptyRoom-v0, grid: {learning_rate: [5e-3, 1e-3, 5e-4]}}

  # Batch size 16, baselines: at the policy rate the search above selected (1e-3 for HPG and GCPG on both envs).
  search_bs16_baselines:
    defaults: {runs: 3, batch_size: 16}
    cells:
      - {folder: benchmarks/results/search/bitflipping8-bs16, algo: hpg, env: sb3_hindsight/BitFlipping8-v0, hyperparams: {baseline: true, learning_rate: 1e-3}, grid: {baseline_learning_rate: [1e-3, 1e-4, 1e-5]}}
      - {folder: benchmarks/results/search/bitflipping8-bs16, algo: gcpg, env: sb3_hindsight/BitFlipping8-v0, hyperparams: {baseline: true, learning_rate: 1e-3}, grid: {baseline_learning_rate: [1e-3, 1e-4, 1e-5]}}
      - {folder: benchmarks/results/search/emptyroom-bs16, algo: hpg, env: sb3_hindsight/EmptyRoom-v0, hyperparams: {baseline: true, learning_rate: 1e-3}, grid: {baseline_learning_rate: [1e-3, 1e-4, 1e-5]}}
      - {folder: benchmarks/results/search/emptyroom-bs16, algo: gcpg, env: sb3_hindsight/EmptyRoom-v0, hyperparams: {baseline: true, learning_rate: 1e-3}, grid: {baseline_learning_rate: [1e-3, 1e-4, 1e-5]}}

  search_floor:
    defaults: {runs: 3}
    cells:
      - {folder: benchmarks/results/search/bitflip8-floor, algo: hpg, env: sb3_hindsight/BitFlipping8-v0, label: HPG+B-floor, hyperparams: {baseline: true, policy_kwargs: *floor}, grid: {learning_rate: [1e-3, 5e-4], baseline_learning_rate: [1e-3, 1e-4, 1e-5]}}
      - {folder: benchmarks/results/search/bitflip8-floor, algo: hac, env: sb3_hindsight/BitFlipping8-v0, label: HAC_MC-floor, hyperparams: {critic: mc, policy_kwargs: *floor}, grid: {learning_rate: [1e-3, 5e-4], critic_learning_rate: [1e-3, 1e-4, 1e-5]}}
      - {folder: benchmarks/results/search/bitflip8-floor, algo: hac, env: sb3_hindsight/BitFlipping8-v0, label: HAC_B-floor, hyperparams: {critic: td, policy_kwargs: *floor}, grid: {learning_rate: [1e-3, 5e-4], critic_learning_rate: [1e-3, 1e-4, 1e-5]}}
      - {folder: benchmarks/results/search/emptyroom-floor, algo: hpg, env: sb3_hindsight/EmptyRoom-v0, label: HPG+B-floor, hyperparams: {baseline: true, policy_kwargs: *floor}, grid: {learning_rate: [1e-3, 5e-4], baseline_learning_rate: [1e-3, 1e-4, 1e-5]}}
      - {folder: benchmarks/results/search/emptyroom-floor, algo: hac, env: sb3_hindsight/EmptyRoom-v0, label: HAC_MC-floor, hyperparams: {critic: mc, policy_kwargs: *floor}, grid: {learning_rate: [1e-3, 5e-4], critic_learning_rate: [1e-3, 1e-4, 1e-5]}}
      - {folder: benchmarks/results/search/emptyroom-floor, algo: hac, env: sb3_hindsight/EmptyRoom-v0, label: HAC_B-floor, hyperparams: {critic: td, policy_kwargs: *floor}, grid: {learning_rate: [1e-3, 5e-4], critic_learning_rate: [1e-3, 1e-4, 1e-5]}}

  # Bit flipping 16, the estimators with a value network (with the floor): critic rates around the ones bit flipping 8
  # selected, 2 seeds per setting (CPU time).
  # HAHC_MC's policy rate: at 5e-4 its runs reach 4-5 within 1500 batches and then fall back (bit flipping 8's rate)
  # ... and around the selection (policy / critic rate): a slower critic at 1e-4, a slower policy
  # A critic that never moves from its near-zero initial output (the actor's advantage is then w * r_{t+1}(g))
  # Ordinary importance sampling for the critic's targets (weighted_critic_targets=False, unbiased for each state),
  # and with the state's own action corrected too
  # The critic's time input scaled to [1/16, 1] instead of the raw 1-based step (seed 0 only)
  # Every achieved goal (max_active_goals=None, the original HPG code's setting for bit flipping) instead of the
  # thesis tables' 8 per episode: HPG, HPG+B and the actor-critics (floor) at their definitive rates, seeds 0-4
  # HAHC_MC-floor's slower actor 5e-5, and HPG+B-floor at 16 bits' own baseline rate 1e-4 (the definitive row's)
  # Eq. 3.10 as the thesis prints it (one target per goal and step, shared by the episodes; an experiment's subclass)
  # (analysis commands on these runs: see the studies' READMEs under benchmarks/studies/)
  # HAC's policy rate at the selected critic rates (the same rise and fall as HAHC_MC's at 5e-4), and HAC_B's critic
  # rate beyond the edge of the grid above and between its values (the rest of R1 from 1e-3 to 1e-5)
  # HPG+B-floor's and HAHC_B-floor's policy rates at bit flipping 8's 5e-4 / 1e-3 (HAHC_B-floor's 1e-3 seeds 0-1 are the
  # critic search's, same run hash): HPG+B-floor keeps 5e-4, HAHC_B-floor selects 1e-4
  # and HPG+B-floor's baseline rate at the selected 5e-4 (1e-5 is in the sweep above): 1e-4, not bit flipping 8's 1e-5
  search_bitflip16_floor:
    cells:
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hac, env: sb3_hindsight/BitFlipping16-v0, label: HAC_MC-floor, runs: 2, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 5e-4}, grid: {critic_learning_rate: [1e-4, 1e-5, 1e-6]}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hac, env: sb3_hindsight/BitFlipping16-v0, label: HAC_B-floor, runs: 2, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 5e-4}, grid: {critic_learning_rate: [1e-4, 1e-5, 1e-6]}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor, runs: 2, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 5e-4}, grid: {critic_learning_rate: [1e-5, 1e-6, 1e-7]}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_B-floor, runs: 2, hyperparams: {critic: expected_sarsa, policy_kwargs: *floor, learning_rate: 1e-3}, grid: {critic_learning_rate: [1e-5, 1e-6, 1e-7]}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor, runs: 2, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 1e-4}, grid: {critic_learning_rate: [1e-5, 1e-6]}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor, runs: 2, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 1e-4, critic_learning_rate: 1e-7}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor, runs: 2, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 5e-5, critic_learning_rate: 1e-6}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor, runs: 2, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 5e-5, critic_learning_rate: 1e-7}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor-frozen, runs: 2, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 1e-4, critic_learning_rate: 0}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor-ordinary, runs: 2, hyperparams: {critic: mc, weighted_critic_targets: false, policy_kwargs: *floor, learning_rate: 1e-4}, grid: {critic_learning_rate: [1e-5, 5e-6, 1e-6, 5e-7]}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor-ordinary-first, runs: 2, hyperparams: {critic: mc, weighted_critic_targets: false, correct_first_action: true, policy_kwargs: *floor, learning_rate: 1e-4, critic_learning_rate: 1e-6}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor-timescale, runs: 1, hyperparams: {critic: mc, policy_kwargs: *floor_time_scaled, learning_rate: 1e-4}, grid: {critic_learning_rate: [1e-5, 1e-6]}}
      - {folder: benchmarks/results/search/bitflip16-allgoals, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor-allgoals, runs: 5, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 1e-4, critic_learning_rate: 1e-7, max_active_goals: null}}
      - {folder: benchmarks/results/search/bitflip16-allgoals, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, label: HPG-allgoals, runs: 5, hyperparams: {learning_rate: 1e-3, max_active_goals: null}}
      - {folder: benchmarks/results/search/bitflip16-allgoals, algo: hac, env: sb3_hindsight/BitFlipping16-v0, label: HAC_B-floor-allgoals, runs: 5, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 5e-4, critic_learning_rate: 1e-4, max_active_goals: null}}
      - {folder: benchmarks/results/search/bitflip16-allgoals, algo: hac, env: sb3_hindsight/BitFlipping16-v0, label: HAC_MC-floor-allgoals, runs: 5, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 1e-4, critic_learning_rate: 1e-5, max_active_goals: null}}
      - {folder: benchmarks/results/search/bitflip16-allgoals, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_B-floor-allgoals, runs: 5, hyperparams: {critic: expected_sarsa, policy_kwargs: *floor, learning_rate: 1e-4, critic_learning_rate: 1e-7, max_active_goals: null}}
      - {folder: benchmarks/results/search/bitflip16-allgoals, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, label: HPG+B-floor-allgoals, runs: 5, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 5e-4, baseline_learning_rate: 1e-5, max_active_goals: null}}
      - {folder: benchmarks/results/search/bitflip16-allgoals, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor-allgoals, runs: 5, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 5e-5, critic_learning_rate: 1e-7, max_active_goals: null}}
      - {folder: benchmarks/results/search/bitflip16-allgoals, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, label: HPG+B-floor-allgoals, runs: 10, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 5e-4, baseline_learning_rate: 1e-4, max_active_goals: null}}
      - {script: benchmarks/studies/hahc_critic/eq310_as_printed.py, folder: benchmarks/results/search/bitflip16-floor, args: --seeds 0 1 --critic-rates 1e-4 1e-5 1e-6}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hac, env: sb3_hindsight/BitFlipping16-v0, label: HAC_MC-floor, runs: 2, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 1e-4, critic_learning_rate: 1e-5}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hac, env: sb3_hindsight/BitFlipping16-v0, label: HAC_B-floor, runs: 2, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 1e-4, critic_learning_rate: 1e-4}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hac, env: sb3_hindsight/BitFlipping16-v0, label: HAC_B-floor, runs: 2, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 5e-4, critic_learning_rate: 1e-3}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hac, env: sb3_hindsight/BitFlipping16-v0, label: HAC_B-floor, runs: 2, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 1e-3, critic_learning_rate: 1e-4}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hac, env: sb3_hindsight/BitFlipping16-v0, label: HAC_B-floor, runs: 2, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 5e-4, critic_learning_rate: 5e-4}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hac, env: sb3_hindsight/BitFlipping16-v0, label: HAC_B-floor, runs: 2, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 5e-4, critic_learning_rate: 5e-5}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, label: HPG+B-floor, runs: 2, hyperparams: {baseline: true, policy_kwargs: *floor, baseline_learning_rate: 1e-5}, grid: {learning_rate: [1e-3, 5e-4, 1e-4]}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, label: HPG+B-floor, runs: 2, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 5e-4}, grid: {baseline_learning_rate: [1e-3, 1e-4, 5e-5]}}
      - {folder: benchmarks/results/search/bitflip16-floor, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_B-floor, runs: 2, hyperparams: {critic: expected_sarsa, policy_kwargs: *floor, critic_learning_rate: 1e-7}, grid: {learning_rate: [1e-3, 5e-4, 1e-4]}}

  # Four rooms, HPG's policy rate (the other estimators take empty room's rates), and HPG+B-floor's.
  # and HPG+B-floor's, at the baseline rate of empty room's search
  # and its baseline rate around 1e-5 at the selected 1e-3 (two of the 10 definitive runs never take off)
  # Seeds 3-13 with the baseline frozen at its near-zero initial output (seeds 3 and 5 never take off in definitive/),
  # and HPG at 1e-3 on the same seeds: is it the baseline?
  # Is it the baseline? Its network draws from torch's generator after the actor's, so the same seed samples other
  # actions: the baseline replaced by constants (b = 0 makes the update exactly HPG's), and HPG with the floor on more
  # seeds
  # It is the generator's state: HPG-floor from the state HPG+B-floor's construction leaves, and from fresh streams
  # (analysis commands on these runs: see the studies' READMEs under benchmarks/studies/)
  # which the committed folder leaves out: run these two sweeps with -f on a new folder and point it there)
  # Every achieved goal (max_active_goals=None) instead of the thesis tables' 8 per episode: HPG and HAHC, and HAC
  # and HPG+B with the floor, at the definitive rows' settings, seeds 0-4 (HPG+B-floor, whose runs can collapse: 0-9)
  search_four_rooms:
    cells:
      - {folder: benchmarks/results/search/fourrooms, algo: hpg, env: sb3_hindsight/FourRooms-v0, runs: 3, grid: {learning_rate: [1e-3, 5e-4, 1e-4, 5e-5]}}
      - {folder: benchmarks/results/search/fourrooms, algo: hpg, env: sb3_hindsight/FourRooms-v0, label: HPG+B-floor, runs: 3, hyperparams: {baseline: true, policy_kwargs: *floor, baseline_learning_rate: 1e-5}, grid: {learning_rate: [1e-3, 1e-4]}}
      - {folder: benchmarks/results/search/fourrooms, algo: hpg, env: sb3_hindsight/FourRooms-v0, label: HPG+B-floor, runs: 3, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 1e-3}, grid: {baseline_learning_rate: [1e-4, 1e-6]}}
      - {folder: benchmarks/results/search/fourrooms-takeoff, algo: hpg, env: sb3_hindsight/FourRooms-v0, label: HPG+B-floor-frozen, seed: 3, runs: 11, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 1e-3, baseline_learning_rate: 0}}
      - {folder: benchmarks/results/search/fourrooms-takeoff, algo: hpg, env: sb3_hindsight/FourRooms-v0, seed: 3, runs: 11, hyperparams: {learning_rate: 1e-3}}
      - {script: benchmarks/studies/four_rooms_takeoff/constant_baseline.py, folder: benchmarks/results/search/fourrooms-takeoff/constant-baseline, args: --values 0 --seeds 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37}
      - {script: benchmarks/studies/four_rooms_takeoff/constant_baseline.py, folder: benchmarks/results/search/fourrooms-takeoff/constant-baseline, args: --values -0.015 0.015 --seeds 3 4}
      - {folder: benchmarks/results/search/fourrooms-takeoff, algo: hpg, env: sb3_hindsight/FourRooms-v0, label: HPG-floor, seed: 3, runs: 23, hyperparams: {policy_kwargs: *floor, learning_rate: 1e-3}}
      - {script: benchmarks/studies/four_rooms_takeoff/generator_state.py, folder: benchmarks/results/search/fourrooms-takeoff/generator-state, args: --modes critic-state --seeds 14 15 16 18}
      - {script: benchmarks/studies/four_rooms_takeoff/generator_state.py, folder: benchmarks/results/search/fourrooms-takeoff/generator-state, args: --modes reseeded --seeds 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37}
      - {folder: benchmarks/results/search/fourrooms-allgoals, algo: hpg, env: sb3_hindsight/FourRooms-v0, label: HPG-allgoals, runs: 5, hyperparams: {learning_rate: 1e-4, max_active_goals: null}}
      - {folder: benchmarks/results/search/fourrooms-allgoals, algo: hahc, env: sb3_hindsight/FourRooms-v0, label: HAHC_MC-allgoals, runs: 5, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-7, max_active_goals: null}}
      - {folder: benchmarks/results/search/fourrooms-allgoals, algo: hac, env: sb3_hindsight/FourRooms-v0, label: HAC_MC-floor-allgoals, runs: 5, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 1e-3, critic_learning_rate: 1e-5, max_active_goals: null}}
      - {folder: benchmarks/results/search/fourrooms-allgoals, algo: hac, env: sb3_hindsight/FourRooms-v0, label: HAC_B-floor-allgoals, runs: 5, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 1e-3, critic_learning_rate: 1e-5, max_active_goals: null}}
      - {folder: benchmarks/results/search/fourrooms-allgoals, algo: hahc, env: sb3_hindsight/FourRooms-v0, label: HAHC_B-allgoals, runs: 5, hyperparams: {critic: expected_sarsa, learning_rate: 5e-4, critic_learning_rate: 1e-7, max_active_goals: null}}
      - {folder: benchmarks/results/search/fourrooms-allgoals, algo: hpg, env: sb3_hindsight/FourRooms-v0, label: HPG+B-floor-allgoals, runs: 10, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 1e-3, baseline_learning_rate: 1e-5, max_active_goals: null}}

  # Four rooms at batch size 16 (3 seeds): GCPG's policy rate (at bit flipping 8's 1e-3 it scored 3.95 against the
  # thesis's 6.12)
  # GCPG+B's baseline rate at the selected 5e-4 (selects 1e-4)
  # HPG+B-floor's policy rate at bit flipping 8's baseline 1e-5, 2 seeds (15-20 min per run; definitive/ runs 1e-3 from
  # seed 2 on)
  search_bs16_four_rooms:
    defaults: {env: sb3_hindsight/FourRooms-v0, folder: benchmarks/results/search/fourrooms-bs16, batch_size: 16}
    cells:
      - {algo: gcpg, runs: 3, grid: {learning_rate: [5e-3, 1e-3, 5e-4, 1e-4]}}
      - {algo: gcpg, runs: 3, hyperparams: {baseline: true, learning_rate: 5e-4}, grid: {baseline_learning_rate: [1e-3, 1e-4, 1e-5]}}
      - {algo: hpg, label: HPG+B-floor, runs: 2, hyperparams: {baseline: true, policy_kwargs: *floor, baseline_learning_rate: 1e-5}, grid: {learning_rate: [1e-3, 5e-4, 1e-4]}}

  # Batch size 16: HPG+B-floor's policy rate on the bit flipping envs at bit flipping 8's baseline 1e-5, then the
  # baseline rate on them and four rooms, 2 seeds (bit flipping 16: 8-15 min per run, four rooms 13-16; definitive/ runs
  # the selected settings from seed 2 on)
  # the baseline rate around 1e-5 at the selected policy rate (bit flipping 8: 5e-4, 16: 1e-3)
  # bit flipping 16 without the floor at that slower baseline (HPG+B at 1e-5 collapses without it)
  # four rooms at search_bs16_four_rooms's policy rate 1e-4: the slower baseline only (15 min per run)
  search_bs16_floor:
    defaults: {runs: 2, batch_size: 16}
    cells:
      - {folder: benchmarks/results/search/bitflipping8-bs16, algo: hpg, env: sb3_hindsight/BitFlipping8-v0, label: HPG+B-floor, hyperparams: {baseline: true, policy_kwargs: *floor, baseline_learning_rate: 1e-5}, grid: {learning_rate: [1e-3, 5e-4, 1e-4]}}
      - {folder: benchmarks/results/search/bitflipping16-bs16, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, label: HPG+B-floor, hyperparams: {baseline: true, policy_kwargs: *floor, baseline_learning_rate: 1e-5}, grid: {learning_rate: [1e-3, 5e-4, 1e-4]}}
      - {folder: benchmarks/results/search/bitflipping8-bs16, algo: hpg, env: sb3_hindsight/BitFlipping8-v0, label: HPG+B-floor, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 5e-4}, grid: {baseline_learning_rate: [1e-4, 1e-6]}}
      - {folder: benchmarks/results/search/bitflipping16-bs16, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, label: HPG+B-floor, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 1e-3}, grid: {baseline_learning_rate: [1e-4, 1e-6]}}
      - {folder: benchmarks/results/search/bitflipping16-bs16, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-6}}
      - {folder: benchmarks/results/search/fourrooms-bs16, algo: hpg, env: sb3_hindsight/FourRooms-v0, label: HPG+B-floor, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 1e-4, baseline_learning_rate: 1e-6}}

  # PyTorch's default initialisation instead of the thesis's truncated normal (std 0.01): see RESULTS.md.
  bitflip8:
    defaults: {env: sb3_hindsight/BitFlipping8-v0, folder: benchmarks/results/definitive/bitflip8, runs: 20}
    cells:
      - {algo: hpg, hyperparams: {learning_rate: 1e-3}}
      - {algo: gcpg, hyperparams: {learning_rate: 5e-4}}
      - {algo: hpg, seed: 3, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {algo: gcpg, seed: 3, hyperparams: {baseline: true, learning_rate: 5e-4, baseline_learning_rate: 1e-4}}
      - {algo: hpg, label: HPG-noIS, hyperparams: {importance_weights: false, learning_rate: 1e-3}}
      - {algo: hpg, label: HPG-torchinit, hyperparams: {learning_rate: 1e-3, policy_kwargs: *torch_init}}
      - {algo: gcpg, label: GCPG-torchinit, hyperparams: {learning_rate: 1e-3, policy_kwargs: *torch_init}}

  # Rates from search_actor_critics: HAC within the thesis's grid for HAC (R1: critic rates down to 1e-5), HAHC within
  # R3 (down to 1e-7). The -critic1e-6 rows are HAC with a critic rate outside R1, the best of our wider grid.
  actor_critics:
    defaults: {env: sb3_hindsight/BitFlipping8-v0, folder: benchmarks/results/definitive/bitflip8, runs: 10}
    cells:
      - {algo: hac, seed: 3, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-5}}
      - {algo: hac, seed: 3, hyperparams: {critic: td, learning_rate: 5e-4, critic_learning_rate: 1e-5}}
      - {algo: hahc, seed: 3, hyperparams: {critic: mc, learning_rate: 1e-3, critic_learning_rate: 1e-7}}
      - {algo: hahc, seed: 3, hyperparams: {critic: expected_sarsa, learning_rate: 1e-3, critic_learning_rate: 1e-6}}
      - {algo: hac, label: HAC_MC-critic1e-6, seed: 3, hyperparams: {critic: mc, learning_rate: 1e-3, critic_learning_rate: 1e-6}}
      - {algo: hac, label: HAC_B-critic1e-6, seed: 3, hyperparams: {critic: td, learning_rate: 1e-3, critic_learning_rate: 1e-6}}

  # Bit flipping 8 at batch size 2 with the original HPG code's budget for this cell (its example config: 5000
  # batches, an evaluation every 50) instead of Table 4.1's 2000 / 20: the thesis's numbers for this cell match this
  # budget (see RESULTS.md). Labels end in -b5000, so the reports and tables keep them apart from the Table 4.1 rows.
  # HAC at the critic rate of the -critic1e-6 rows: whether the slower critic stops the decline after the peak
  # (analysis commands on these runs: see the studies' READMEs under benchmarks/studies/)
  # of the cells a search ran are not committed here, so those runs go unchecked):
  # (analysis commands on these runs: see the studies' READMEs under benchmarks/studies/)
  bitflip8_b5000:
    defaults: {env: sb3_hindsight/BitFlipping8-v0, folder: benchmarks/results/definitive/bitflip8-b5000, runs: 10}
    cells:
      - {algo: hpg, label: HPG-b5000, n_batches: 5000, eval_freq: 50, hyperparams: {learning_rate: 1e-3}}
      - {algo: gcpg, label: GCPG-b5000, n_batches: 5000, eval_freq: 50, hyperparams: {learning_rate: 5e-4}}
      - {algo: hpg, label: HPG+B-b5000, seed: 3, n_batches: 5000, eval_freq: 50, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {algo: gcpg, label: GCPG+B-b5000, seed: 3, n_batches: 5000, eval_freq: 50, hyperparams: {baseline: true, learning_rate: 5e-4, baseline_learning_rate: 1e-4}}
      - {algo: hac, label: HAC_MC-b5000, seed: 3, n_batches: 5000, eval_freq: 50, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-5}}
      - {algo: hac, label: HAC_B-b5000, seed: 3, n_batches: 5000, eval_freq: 50, hyperparams: {critic: td, learning_rate: 5e-4, critic_learning_rate: 1e-5}}
      - {algo: hahc, label: HAHC_MC-b5000, seed: 3, n_batches: 5000, eval_freq: 50, hyperparams: {critic: mc, learning_rate: 1e-3, critic_learning_rate: 1e-7}}
      - {algo: hahc, label: HAHC_B-b5000, seed: 3, n_batches: 5000, eval_freq: 50, hyperparams: {critic: expected_sarsa, learning_rate: 1e-3, critic_learning_rate: 1e-6}}
      - {algo: hac, label: HAC_MC-critic1e-6-b5000, seed: 3, n_batches: 5000, eval_freq: 50, hyperparams: {critic: mc, learning_rate: 1e-3, critic_learning_rate: 1e-6}}
      - {algo: hac, label: HAC_B-critic1e-6-b5000, seed: 3, n_batches: 5000, eval_freq: 50, hyperparams: {critic: td, learning_rate: 1e-3, critic_learning_rate: 1e-6}}

  # HPG+B / GCPG / GCPG+B / HAC rates: bit flipping 8's search for bit flipping 16, empty room's for both grid worlds (within
  # the thesis's grid R1; HAHC's critic within R3). Settings outside R1 that our wider grid found better are extra rows.
  bitflip16:
    defaults: {env: sb3_hindsight/BitFlipping16-v0, folder: benchmarks/results/definitive/bitflip16, runs: 10}
    cells:
      - {algo: hpg, hyperparams: {learning_rate: 1e-3}}
      - {algo: gcpg, hyperparams: {learning_rate: 5e-4}}
      - {algo: gcpg, hyperparams: {baseline: true, learning_rate: 5e-4, baseline_learning_rate: 1e-4}}
      - {algo: hahc, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-7}}
      - {algo: hpg, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {algo: hac, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-5}}
      - {algo: hac, hyperparams: {critic: td, learning_rate: 5e-4, critic_learning_rate: 1e-5}}
      - {algo: hahc, hyperparams: {critic: expected_sarsa, learning_rate: 1e-3, critic_learning_rate: 1e-6}}

  # Outside R1 (the searches' best): not run as definitive cells yet (CPU time); RUNS_GRID_EXTRA=5 runs them.
  empty_room:
    defaults: {env: sb3_hindsight/EmptyRoom-v0, folder: benchmarks/results/definitive/emptyroom, runs: 10}
    cells:
      - {algo: hpg, seed: 3, hyperparams: {learning_rate: 1e-3}}
      - {algo: gcpg, seed: 3, hyperparams: {learning_rate: 1e-4}}
      - {algo: hahc, seed: 0, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-7}}
      - {algo: hahc, seed: 0, hyperparams: {critic: expected_sarsa, learning_rate: 5e-4, critic_learning_rate: 1e-7}}
      - {algo: gcpg, seed: 3, hyperparams: {baseline: true, learning_rate: 1e-4, baseline_learning_rate: 1e-5}}
      - {algo: hpg, seed: 3, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {algo: hac, seed: 3, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-5}}
      - {algo: hac, seed: 3, hyperparams: {critic: td, learning_rate: 5e-4, critic_learning_rate: 1e-5}}

  # HPG at search_four_rooms's rate
  four_rooms:
    defaults: {env: sb3_hindsight/FourRooms-v0, folder: benchmarks/results/definitive/fourrooms, runs: 10}
    cells:
      - {algo: hpg, seed: 3, hyperparams: {learning_rate: 1e-4}}
      - {algo: gcpg, seed: 0, hyperparams: {learning_rate: 1e-4}}
      - {algo: hahc, seed: 0, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-7}}
      - {algo: hahc, seed: 0, hyperparams: {critic: expected_sarsa, learning_rate: 5e-4, critic_learning_rate: 1e-7}}
      - {algo: gcpg, seed: 0, hyperparams: {baseline: true, learning_rate: 1e-4, baseline_learning_rate: 1e-5}}
      - {algo: hpg, seed: 0, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {algo: hac, seed: 0, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-5}}
      - {algo: hac, seed: 0, hyperparams: {critic: td, learning_rate: 5e-4, critic_learning_rate: 1e-5}}

  # Batch size 16 (HPG/GCPG family), at the rates of search_bs16 / search_bs16_baselines (bit flipping 8, empty room),
  # search_bs16_four_rooms (GCPG, GCPG+B and HPG+B-floor on four rooms) and search_bs16_floor (HPG+B-floor on the bit
  # flipping envs). The other cells of bit flipping 16, and HPG and HPG+B on four rooms, were not searched at this batch
  # size (CPU time): they take bit flipping 8's rates. On these two envs HPG+B is also run with the original code's
  # probability floor (label HPG+B-floor; see definitive_floor).
  # env:results folder:GCPG(+B) policy rate:HPG+B baseline rate:GCPG+B baseline rate:runs of HPG and GCPG:of HPG+B:
  # of GCPG+B:of HPG+B-floor:HPG+B-floor policy rate:first seeds of HPG,GCPG,GCPG+B,HPG+B,HPG+B-floor (after the seeds
  # of a search of that setting; HPG's and HPG+B's policy rate is 1e-3 everywhere)
  # Bit flipping 16's HPG+B-floor at a baseline rate below R1, the best of search_bs16_floor: no decline after the peak
  bs16:
    defaults: {batch_size: 16}
    cells:
      - {folder: benchmarks/results/definitive/bitflip8, algo: hpg, env: sb3_hindsight/BitFlipping8-v0, seed: 3, runs: 10, hyperparams: {learning_rate: 1e-3}}
      - {folder: benchmarks/results/definitive/bitflip8, algo: gcpg, env: sb3_hindsight/BitFlipping8-v0, seed: 3, runs: 10, hyperparams: {learning_rate: 1e-3}}
      - {folder: benchmarks/results/definitive/bitflip8, algo: gcpg, env: sb3_hindsight/BitFlipping8-v0, seed: 3, runs: 10, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip8, algo: hpg, env: sb3_hindsight/BitFlipping8-v0, seed: 3, runs: 10, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip8, algo: hpg, env: sb3_hindsight/BitFlipping8-v0, label: HPG+B-floor, seed: 2, runs: 10, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 5e-4, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/emptyroom, algo: hpg, env: sb3_hindsight/EmptyRoom-v0, seed: 3, runs: 10, hyperparams: {learning_rate: 1e-3}}
      - {folder: benchmarks/results/definitive/emptyroom, algo: gcpg, env: sb3_hindsight/EmptyRoom-v0, seed: 3, runs: 10, hyperparams: {learning_rate: 1e-3}}
      - {folder: benchmarks/results/definitive/emptyroom, algo: gcpg, env: sb3_hindsight/EmptyRoom-v0, seed: 3, runs: 10, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-4}}
      - {folder: benchmarks/results/definitive/emptyroom, algo: hpg, env: sb3_hindsight/EmptyRoom-v0, seed: 3, runs: 10, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, seed: 0, runs: 10, hyperparams: {learning_rate: 1e-3}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: gcpg, env: sb3_hindsight/BitFlipping16-v0, seed: 0, runs: 10, hyperparams: {learning_rate: 1e-3}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: gcpg, env: sb3_hindsight/BitFlipping16-v0, seed: 0, runs: 10, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, seed: 0, runs: 10, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, label: HPG+B-floor, seed: 2, runs: 8, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/fourrooms, algo: hpg, env: sb3_hindsight/FourRooms-v0, seed: 0, runs: 10, hyperparams: {learning_rate: 1e-3}}
      - {folder: benchmarks/results/definitive/fourrooms, algo: gcpg, env: sb3_hindsight/FourRooms-v0, seed: 3, runs: 10, hyperparams: {learning_rate: 5e-4}}
      - {folder: benchmarks/results/definitive/fourrooms, algo: gcpg, env: sb3_hindsight/FourRooms-v0, seed: 3, runs: 10, hyperparams: {baseline: true, learning_rate: 5e-4, baseline_learning_rate: 1e-4}}
      - {folder: benchmarks/results/definitive/fourrooms, algo: hpg, env: sb3_hindsight/FourRooms-v0, seed: 0, runs: 10, hyperparams: {baseline: true, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/fourrooms, algo: hpg, env: sb3_hindsight/FourRooms-v0, label: HPG+B-floor, seed: 2, runs: 9, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 1e-4, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, label: HPG+B-floor-baseline1e-6, seed: 2, runs: 8, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 1e-3, baseline_learning_rate: 1e-6}}

  # Definitive -floor rows at search_floor's selections (bit flipping 8's reused for 16 bits, empty room's for four
  # rooms), and bit flipping 8's HPG+B-floor and HAC-floor rows at the original code's 5000-batch budget too.
  # env:results folder:policy rate:HAC_MC's policy rate:runs:HAC_MC critic rate:HAC_B critic rate:first seeds of
  # HPG+B-floor,HAC_MC-floor,HAC_B-floor (after the seeds of a search of that setting)
  # HAHC on bit flipping 16 with the floor, at search_bitflip16_floor's rates
  # HPG+B-floor on bit flipping 16 at the baseline rate search_bitflip16_floor selected, 1e-4 (bit flipping 8's 1e-5,
  # in the loop above, is its other setting); seeds from 2, after the search's 0-1
  definitive_floor:
    cells:
      - {folder: benchmarks/results/definitive/bitflip8, algo: hpg, env: sb3_hindsight/BitFlipping8-v0, label: HPG+B-floor, seed: 3, runs: 10, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 5e-4, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip8, algo: hac, env: sb3_hindsight/BitFlipping8-v0, label: HAC_MC-floor, seed: 3, runs: 10, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 5e-4, critic_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip8, algo: hac, env: sb3_hindsight/BitFlipping8-v0, label: HAC_B-floor, seed: 3, runs: 10, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 5e-4, critic_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/emptyroom, algo: hpg, env: sb3_hindsight/EmptyRoom-v0, label: HPG+B-floor, seed: 3, runs: 10, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/emptyroom, algo: hac, env: sb3_hindsight/EmptyRoom-v0, label: HAC_MC-floor, seed: 3, runs: 10, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 1e-3, critic_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/emptyroom, algo: hac, env: sb3_hindsight/EmptyRoom-v0, label: HAC_B-floor, seed: 3, runs: 10, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 1e-3, critic_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, label: HPG+B-floor, seed: 2, runs: 8, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 5e-4, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: hac, env: sb3_hindsight/BitFlipping16-v0, label: HAC_MC-floor, seed: 2, runs: 8, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 1e-4, critic_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: hac, env: sb3_hindsight/BitFlipping16-v0, label: HAC_B-floor, seed: 2, runs: 8, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 5e-4, critic_learning_rate: 1e-4}}
      - {folder: benchmarks/results/definitive/fourrooms, algo: hpg, env: sb3_hindsight/FourRooms-v0, label: HPG+B-floor, seed: 3, runs: 10, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 1e-3, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/fourrooms, algo: hac, env: sb3_hindsight/FourRooms-v0, label: HAC_MC-floor, seed: 0, runs: 10, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 1e-3, critic_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/fourrooms, algo: hac, env: sb3_hindsight/FourRooms-v0, label: HAC_B-floor, seed: 0, runs: 10, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 1e-3, critic_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip8-b5000, algo: hpg, env: sb3_hindsight/BitFlipping8-v0, label: HPG+B-floor-b5000, seed: 3, runs: 10, n_batches: 5000, eval_freq: 50, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 5e-4, baseline_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip8-b5000, algo: hac, env: sb3_hindsight/BitFlipping8-v0, label: HAC_MC-floor-b5000, seed: 3, runs: 10, n_batches: 5000, eval_freq: 50, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 5e-4, critic_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip8-b5000, algo: hac, env: sb3_hindsight/BitFlipping8-v0, label: HAC_B-floor-b5000, seed: 3, runs: 10, n_batches: 5000, eval_freq: 50, hyperparams: {critic: td, policy_kwargs: *floor, learning_rate: 5e-4, critic_learning_rate: 1e-5}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor, seed: 2, runs: 8, hyperparams: {critic: mc, policy_kwargs: *floor, learning_rate: 1e-4, critic_learning_rate: 1e-7}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_MC-floor-ordinary, seed: 2, runs: 8, hyperparams: {critic: mc, weighted_critic_targets: false, policy_kwargs: *floor, learning_rate: 1e-4, critic_learning_rate: 1e-6}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: hahc, env: sb3_hindsight/BitFlipping16-v0, label: HAHC_B-floor, seed: 2, runs: 8, hyperparams: {critic: expected_sarsa, policy_kwargs: *floor, learning_rate: 1e-4, critic_learning_rate: 1e-7}}
      - {folder: benchmarks/results/definitive/bitflip16, algo: hpg, env: sb3_hindsight/BitFlipping16-v0, label: HPG+B-floor, seed: 2, runs: 8, hyperparams: {baseline: true, policy_kwargs: *floor, learning_rate: 5e-4, baseline_learning_rate: 1e-4}}

  # FetchPush and Ms. Pac-man at a REDUCED budget (CPU): 1000 of the thesis's 40000 batches at batch size 2 and 600
  # of 12500 at batch size 16, 21 evaluations (every 50 / 30 batches) of 64 / 60 episodes instead of 101 of 512 /
  # 240, two runs per cell instead of 10. The full-budget commands (GPU machine) are in benchmarks/studies/large_envs/large_envs.py's
  # docstring.
  # FetchPush at batch size 2: the thesis's whole training budget (40000 batches, an evaluation every 400) fits a CPU,
  # 1.3-1.8 h per run on one core with 64 greedy episodes per evaluation instead of the thesis's 512.
  # Ms. Pac-man at batch size 2: the thesis's whole protocol (40000 batches, 101 evaluations of 240 episodes) but fewer
  # runs (HPG seeds 0-1, GCPG seed 0), at the configs' rate; 2.4-2.8 h per run on one core (a stopped run continues
  # from its checkpoint).
  # FetchPush at batch size 16, HPG at R2's largest rate for 1500 of 12500 batches (seed 0; see RESULTS.md)
  # FetchPush at batch size 16, HPG and GCPG at 1e-4 for 4000 of 12500 batches (seeds 0-1; 1.3-1.9 h per run on one
  # core)
  # Ms. Pac-man at batch size 16, HPG at 1e-4 at the reduced budget above (600 batches, seeds 0-1; about 30 minutes per run)
  # Ms. Pac-man at batch size 16, HPG and GCPG at the configs' rate for 2000 of 12500 batches (seeds 0-1; 1-2.6 h
  # per run on one core)
  # The same HPG runs without the thesis's cap of 3 active goals per episode (every achieved goal; 1.3-1.8 h per run)
  # FetchPush at batch size 2, HPG at both extremes of R2 (seed 0; the thesis's search picked an extreme, ours is R2's middle)
  large_envs_reduced:
    cells:
      - {folder: benchmarks/results/reduced/fetchpush, algo: hpg, env: sb3_hindsight/FetchPushDiscrete-v0, runs: 2, batch_size: 2, n_batches: 1000, eval_freq: 50, eval_episodes: 64}
      - {folder: benchmarks/results/reduced/mspacman, algo: hpg, env: sb3_hindsight/MsPacmanGoal-v0, runs: 2, batch_size: 2, n_batches: 1000, eval_freq: 50, eval_episodes: 60}
      - {folder: benchmarks/results/reduced/fetchpush, algo: gcpg, env: sb3_hindsight/FetchPushDiscrete-v0, runs: 2, batch_size: 2, n_batches: 1000, eval_freq: 50, eval_episodes: 64}
      - {folder: benchmarks/results/reduced/mspacman, algo: gcpg, env: sb3_hindsight/MsPacmanGoal-v0, runs: 2, batch_size: 2, n_batches: 1000, eval_freq: 50, eval_episodes: 60}
      - {folder: benchmarks/results/reduced/fetchpush, algo: hpg, env: sb3_hindsight/FetchPushDiscrete-v0, runs: 2, batch_size: 16, n_batches: 600, eval_freq: 30, eval_episodes: 64}
      - {folder: benchmarks/results/reduced/mspacman, algo: hpg, env: sb3_hindsight/MsPacmanGoal-v0, runs: 2, batch_size: 16, n_batches: 600, eval_freq: 30, eval_episodes: 60}
      - {folder: benchmarks/results/reduced/fetchpush, algo: gcpg, env: sb3_hindsight/FetchPushDiscrete-v0, runs: 2, batch_size: 16, n_batches: 600, eval_freq: 30, eval_episodes: 64}
      - {folder: benchmarks/results/reduced/mspacman, algo: gcpg, env: sb3_hindsight/MsPacmanGoal-v0, runs: 2, batch_size: 16, n_batches: 600, eval_freq: 30, eval_episodes: 60}
      - {folder: benchmarks/results/reduced/fetchpush-b40000, algo: hpg, env: sb3_hindsight/FetchPushDiscrete-v0, runs: 2, batch_size: 2, eval_episodes: 64}
      - {folder: benchmarks/results/reduced/fetchpush-b40000, algo: gcpg, env: sb3_hindsight/FetchPushDiscrete-v0, runs: 2, batch_size: 2, eval_episodes: 64}
      - {folder: benchmarks/results/reduced/mspacman-b40000, algo: hpg, env: sb3_hindsight/MsPacmanGoal-v0, runs: 2, batch_size: 2}
      - {folder: benchmarks/results/reduced/mspacman-b40000, algo: gcpg, env: sb3_hindsight/MsPacmanGoal-v0, runs: 1, batch_size: 2}
      - {folder: benchmarks/results/search/fetchpush-bs16-b1500, algo: hpg, env: sb3_hindsight/FetchPushDiscrete-v0, runs: 1, batch_size: 16, n_batches: 1500, eval_episodes: 64, hyperparams: {learning_rate: 1e-4}}
      - {folder: benchmarks/results/reduced/fetchpush-bs16-b4000, algo: hpg, env: sb3_hindsight/FetchPushDiscrete-v0, runs: 2, batch_size: 16, n_batches: 4000, eval_episodes: 64, hyperparams: {learning_rate: 1e-4}}
      - {folder: benchmarks/results/reduced/fetchpush-bs16-b4000, algo: gcpg, env: sb3_hindsight/FetchPushDiscrete-v0, runs: 2, batch_size: 16, n_batches: 4000, eval_episodes: 64, hyperparams: {learning_rate: 1e-4}}
      - {folder: benchmarks/results/search/mspacman-bs16-lr1e-4, algo: hpg, env: sb3_hindsight/MsPacmanGoal-v0, runs: 2, batch_size: 16, n_batches: 600, eval_freq: 30, eval_episodes: 60, hyperparams: {learning_rate: 1e-4}}
      - {folder: benchmarks/results/reduced/mspacman-bs16-b2000, algo: hpg, env: sb3_hindsight/MsPacmanGoal-v0, runs: 2, batch_size: 16, n_batches: 2000, eval_freq: 125, eval_episodes: 60}
      - {folder: benchmarks/results/reduced/mspacman-bs16-b2000, algo: gcpg, env: sb3_hindsight/MsPacmanGoal-v0, runs: 2, batch_size: 16, n_batches: 2000, eval_freq: 125, eval_episodes: 60}
      - {folder: benchmarks/results/search/mspacman-bs16-allgoals, algo: hpg, env: sb3_hindsight/MsPacmanGoal-v0, label: HPG-allgoals, runs: 2, batch_size: 16, n_batches: 2000, eval_freq: 125, eval_episodes: 60, hyperparams: {max_active_goals: null}}
      - {folder: benchmarks/results/search/fetchpush-b40000, algo: hpg, env: sb3_hindsight/FetchPushDiscrete-v0, runs: 1, batch_size: 2, eval_episodes: 64, grid: {learning_rate: [1e-5, 5e-5, 1e-4]}}

  # The reference row: SB3's DQN + HerReplayBuffer under the same protocol and budgets (benchmarks/dqn_her.py).
  dqn_her:
    defaults: {folder: benchmarks/results/dqn_her}
    cells:
      - {script: benchmarks/dqn_her.py, args: --env sb3_hindsight/BitFlipping8-v0 --seeds 0 1 2 3 4 5 6 7 8 9 --n-batches 2000 --eval-freq 20}
      - {script: benchmarks/dqn_her.py, args: --env sb3_hindsight/EmptyRoom-v0 --seeds 0 1 2 3 4 5 6 7 8 9 --n-batches 2200 --eval-freq 22}
      - {script: benchmarks/dqn_her.py, args: --env sb3_hindsight/BitFlipping16-v0 --seeds 0 1 2 3 --n-batches 15000 --eval-freq 150}
      - {script: benchmarks/dqn_her.py, args: --env sb3_hindsight/FourRooms-v0 --seeds 0 1 2 3 4 --n-batches 10000 --eval-freq 100}

  # The actor-critics' rules at episode ends, beside the thesis's (its rows are the definitive cells of the same rates):
  # -bootstrap bootstraps V where a relabelled episode's data was cut short (the episode ended at the goal it pursued),
  # -pursued puts the pursued goals in the actor's goal set; seeds paired with the definitive rows'.
  # four rooms (10-20 min a run on a loaded 2-core machine): both changes together, Monte-Carlo critics only
  # HAC_MC's single changes at 10 seeds: bootstrap's gain over the thesis rule is the largest
  episode_ends:
    cells:
      - {folder: benchmarks/results/episode_ends/bitflipping8, algo: hac, env: sb3_hindsight/BitFlipping8-v0, label: HAC_MC-bootstrap, seed: 3, runs: 10, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-5, bootstrap_cut_short: true, include_pursued_goals: false}}
      - {folder: benchmarks/results/episode_ends/bitflipping8, algo: hac, env: sb3_hindsight/BitFlipping8-v0, label: HAC_MC-pursued, seed: 3, runs: 10, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-5, bootstrap_cut_short: false, include_pursued_goals: true}}
      - {folder: benchmarks/results/episode_ends/bitflipping8, algo: hac, env: sb3_hindsight/BitFlipping8-v0, label: HAC_MC-bootstrap-pursued, seed: 3, runs: 5, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-5, bootstrap_cut_short: true, include_pursued_goals: true}}
      - {folder: benchmarks/results/episode_ends/bitflipping8, algo: hac, env: sb3_hindsight/BitFlipping8-v0, label: HAC_B-bootstrap, seed: 3, runs: 5, hyperparams: {critic: td, learning_rate: 5e-4, critic_learning_rate: 1e-5, bootstrap_cut_short: true, include_pursued_goals: false}}
      - {folder: benchmarks/results/episode_ends/bitflipping8, algo: hac, env: sb3_hindsight/BitFlipping8-v0, label: HAC_B-pursued, seed: 3, runs: 5, hyperparams: {critic: td, learning_rate: 5e-4, critic_learning_rate: 1e-5, bootstrap_cut_short: false, include_pursued_goals: true}}
      - {folder: benchmarks/results/episode_ends/bitflipping8, algo: hac, env: sb3_hindsight/BitFlipping8-v0, label: HAC_B-bootstrap-pursued, seed: 3, runs: 5, hyperparams: {critic: td, learning_rate: 5e-4, critic_learning_rate: 1e-5, bootstrap_cut_short: true, include_pursued_goals: true}}
      - {folder: benchmarks/results/episode_ends/bitflipping8, algo: hahc, env: sb3_hindsight/BitFlipping8-v0, label: HAHC_MC-bootstrap, seed: 3, runs: 5, hyperparams: {critic: mc, learning_rate: 1e-3, critic_learning_rate: 1e-7, bootstrap_cut_short: true, include_pursued_goals: false}}
      - {folder: benchmarks/results/episode_ends/bitflipping8, algo: hahc, env: sb3_hindsight/BitFlipping8-v0, label: HAHC_MC-pursued, seed: 3, runs: 5, hyperparams: {critic: mc, learning_rate: 1e-3, critic_learning_rate: 1e-7, bootstrap_cut_short: false, include_pursued_goals: true}}
      - {folder: benchmarks/results/episode_ends/bitflipping8, algo: hahc, env: sb3_hindsight/BitFlipping8-v0, label: HAHC_MC-bootstrap-pursued, seed: 3, runs: 5, hyperparams: {critic: mc, learning_rate: 1e-3, critic_learning_rate: 1e-7, bootstrap_cut_short: true, include_pursued_goals: true}}
      - {folder: benchmarks/results/episode_ends/bitflipping8, algo: hahc, env: sb3_hindsight/BitFlipping8-v0, label: HAHC_B-bootstrap, seed: 3, runs: 5, hyperparams: {critic: expected_sarsa, learning_rate: 1e-3, critic_learning_rate: 1e-6, bootstrap_cut_short: true, include_pursued_goals: false}}
      - {folder: benchmarks/results/episode_ends/bitflipping8, algo: hahc, env: sb3_hindsight/BitFlipping8-v0, label: HAHC_B-pursued, seed: 3, runs: 5, hyperparams: {critic: expected_sarsa, learning_rate: 1e-3, critic_learning_rate: 1e-6, bootstrap_cut_short: false, include_pursued_goals: true}}
      - {folder: benchmarks/results/episode_ends/bitflipping8, algo: hahc, env: sb3_hindsight/BitFlipping8-v0, label: HAHC_B-bootstrap-pursued, seed: 3, runs: 5, hyperparams: {critic: expected_sarsa, learning_rate: 1e-3, critic_learning_rate: 1e-6, bootstrap_cut_short: true, include_pursued_goals: true}}
      - {folder: benchmarks/results/episode_ends/fourrooms, algo: hac, env: sb3_hindsight/FourRooms-v0, label: HAC_MC-bootstrap-pursued, seed: 0, runs: 3, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-5, bootstrap_cut_short: true, include_pursued_goals: true}}
      - {folder: benchmarks/results/episode_ends/fourrooms, algo: hahc, env: sb3_hindsight/FourRooms-v0, label: HAHC_MC-bootstrap-pursued, seed: 0, runs: 3, hyperparams: {critic: mc, learning_rate: 5e-4, critic_learning_rate: 1e-7, bootstrap_cut_short: true, include_pursued_goals: true}}

  # Beyond the thesis: HPPO (zoo_configs/hppo.yml) on the thesis's tasks at its budgets in episodes, the README's
  # HPPO column (benchmarks/studies/hppo/README.md).
  hppo_thesis:
    defaults: {algo: hppo, folder: benchmarks/results/hppo/thesis, label: HPPO}
    cells:
      - {env: sb3_hindsight/BitFlipping8-v0, runs: 10}
      - {env: sb3_hindsight/EmptyRoom-v0, runs: 10}
      - {env: sb3_hindsight/FourRooms-v0, runs: 10}
      - {env: sb3_hindsight/BitFlipping16-v0, runs: 10}

  # Beyond the thesis: HPG's defaults (docs/guide/struggles.rst) on the thesis's tasks at batch size 4, at its budgets
  # in episodes, seeds 3-9, the README's "HPG defaults" column (benchmarks/studies/random_starts/thesis_pairs.py pairs
  # them by seed with the definitive HPG rows).
  hpg_defaults:
    defaults:
      algo: hpg
      folder: benchmarks/results/hpg_defaults
      label: HPG defaults
      seed: 3
      runs: 7
      batch_size: 4
      hyperparams:
        policy_kwargs: "dict(net_arch=[256, 256], activation_fn=nn.ReLU, weight_init='default', relative_goal=True, raw_goal=False)"
        learning_rate: 3e-4
        baseline: false
        max_active_goals: 8
        pursued_goal_weight: 1.0
        gamma: 0.9
    cells:
      - {env: sb3_hindsight/BitFlipping8-v0, n_batches: 1000, eval_freq: 10}
      - {env: sb3_hindsight/BitFlipping16-v0, n_batches: 7500, eval_freq: 75}
      - {env: sb3_hindsight/EmptyRoom-v0, n_batches: 1100, eval_freq: 11}
      - {env: sb3_hindsight/FourRooms-v0, n_batches: 5000, eval_freq: 50}
