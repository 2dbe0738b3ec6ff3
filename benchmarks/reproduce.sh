#!/usr/bin/env bash
# Reproduction of the thesis tables, in resumable parts: every command below is a `sb3-hindsight sweep` that skips
# the runs it already finished, so the script can be stopped and re-run.
# Usage: bash benchmarks/reproduce.sh [PART ...]   (default: all, in this order)
#   searches:    search_bitflip8 search_actor_critics search_empty_room search_hpgb_policy_rate search_bs16
#                search_bs16_baselines search_floor search_bitflip16_floor search_four_rooms
#                search_bs16_four_rooms search_bs16_floor
#   definitive:  bitflip8 actor_critics bitflip8_b5000 bitflip16 empty_room four_rooms bs16 definitive_floor
#                large_envs_reduced
#   reference:   dqn_her
#   beyond the thesis: episode_ends
# Env: RUNS* (seeds per cell, defaults below), WORKERS (parallel runs), OUT, NO_REPORTS=1 (skip the reports),
#   DRY_RUN=1 (train nothing: every sweep and analysis script lists its runs that are not finished, "to train:
#   <folder>"; the reports are skipped). On the committed results no run is listed.
#
# Learning rates come from the searches under benchmarks/results/search/ (a subset of the thesis grid R1/R3;
# see benchmarks/results/RESULTS.md). Seeds: as many as CPU time allowed on a 2-core machine, marked in the
# tables; the thesis used 20 definitive runs per cell. A definitive cell whose setting a search ran starts after the
# search's seeds (--seed 3 after a 3-seed search, --seed 2 after a 2-seed one; at any budget, since a longer run of a
# seed trains on the shorter run's batches first), so no definitive run repeats a search run (tests/test_seeds.py).
# Cells still short of their seeds (CPU time): bit flipping 16's eight cells after a 2-seed search have seeds 2-9
# (8 runs; RUNS_FLOOR_16=10 RUNS_HAHC_FLOOR_16=10 RUNS_FLOOR_16_BASELINE=10 RUNS_BS16_FLOOR_16=10 adds seeds 10-11),
# four rooms' HPG+B-floor at batch size 16 seeds 2-10 (9 runs; RUNS_BS16_FLOOR_FOUR=10 adds seed 11), each with
# `bash benchmarks/reproduce.sh definitive_floor bs16`.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-benchmarks/results/definitive}
WORKERS=${WORKERS:-1}
TORCH_INIT="policy_kwargs=\"dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='default')\""
sweep() { eval sb3-hindsight sweep --workers "$WORKERS" ${DRY_RUN:+--dry-run} "$@"; }
# the analysis scripts train runs of their own, outside the sweeps
script() { python "$@" ${DRY_RUN:+--dry-run}; }

bitflip8() {
  local env=sb3_hindsight/BitFlipping8-v0 f=$OUT/bitflip8 runs=${RUNS:-20}
  sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=1e-3
  sweep --algo gcpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=5e-4
  sweep --algo hpg --env $env --runs "$runs" -f $f --seed 3 --hyperparams baseline=True learning_rate=1e-3 \
    baseline_learning_rate=1e-5
  sweep --algo gcpg --env $env --runs "$runs" -f $f --seed 3 --hyperparams baseline=True learning_rate=5e-4 \
    baseline_learning_rate=1e-4
  sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams importance_weights=False learning_rate=1e-3 --label HPG-noIS
  # PyTorch's default initialisation instead of the thesis's truncated normal (std 0.01): see RESULTS.md.
  sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=1e-3 "$TORCH_INIT" --label HPG-torchinit
  sweep --algo gcpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=1e-3 "$TORCH_INIT" --label GCPG-torchinit
}

actor_critics() {
  # Rates from search_actor_critics: HAC within the thesis's grid for HAC (R1: critic rates down to 1e-5), HAHC within
  # R3 (down to 1e-7). The -critic1e-6 rows are HAC with a critic rate outside R1, the best of our wider grid.
  local env=sb3_hindsight/BitFlipping8-v0 f=$OUT/bitflip8 runs=${RUNS_AC:-10}
  sweep --algo hac --env $env --runs "$runs" -f $f --seed 3 --hyperparams critic=mc learning_rate=5e-4 \
    critic_learning_rate=1e-5
  sweep --algo hac --env $env --runs "$runs" -f $f --seed 3 --hyperparams critic=td learning_rate=5e-4 \
    critic_learning_rate=1e-5
  sweep --algo hahc --env $env --runs "$runs" -f $f --seed 3 --hyperparams critic=mc learning_rate=1e-3 \
    critic_learning_rate=1e-7
  sweep --algo hahc --env $env --runs "$runs" -f $f --seed 3 --hyperparams critic=expected_sarsa learning_rate=1e-3 \
    critic_learning_rate=1e-6
  sweep --algo hac --env $env --runs "$runs" -f $f --seed 3 --hyperparams critic=mc learning_rate=1e-3 \
    critic_learning_rate=1e-6 --label HAC_MC-critic1e-6
  sweep --algo hac --env $env --runs "$runs" -f $f --seed 3 --hyperparams critic=td learning_rate=1e-3 \
    critic_learning_rate=1e-6 --label HAC_B-critic1e-6
}

# HPG+B / GCPG / GCPG+B / HAC rates: bit flipping 8's search for bit flipping 16, empty room's for both grid worlds (within
# the thesis's grid R1; HAHC's critic within R3). Settings outside R1 that our wider grid found better are extra rows.
bitflip16() {
  local env=sb3_hindsight/BitFlipping16-v0 f=$OUT/bitflip16 runs=${RUNS_16:-10}
  sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=1e-3
  sweep --algo gcpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=5e-4
  sweep --algo gcpg --env $env --runs "$runs" -f $f --hyperparams baseline=True learning_rate=5e-4 baseline_learning_rate=1e-4
  sweep --algo hahc --env $env --runs "$runs" -f $f --hyperparams critic=mc learning_rate=5e-4 critic_learning_rate=1e-7
  sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams baseline=True learning_rate=1e-3 \
    baseline_learning_rate=1e-5
  sweep --algo hac --env $env --runs "$runs" -f $f --hyperparams critic=mc learning_rate=5e-4 critic_learning_rate=1e-5
  sweep --algo hac --env $env --runs "$runs" -f $f --hyperparams critic=td learning_rate=5e-4 critic_learning_rate=1e-5
  sweep --algo hahc --env $env --runs "$runs" -f $f --hyperparams critic=expected_sarsa learning_rate=1e-3 \
    critic_learning_rate=1e-6
}

# Both grid worlds, every algorithm of the thesis tables (batch size 2). $4: HPG's policy rate; $5: the labels whose
# setting this env's search ran (3 seeds), which start at seed 3.
grid_world() {
  local env=$1 f=$2 runs=$3 hpg_rate=${4:-1e-3} searched=" ${5:-} "
  first_seed() { case "$searched" in *" $1 "*) echo 3 ;; *) echo 0 ;; esac; }
  sweep --algo hpg --env $env --runs "$runs" -f $f --seed "$(first_seed HPG)" --hyperparams learning_rate=$hpg_rate
  sweep --algo gcpg --env $env --runs "$runs" -f $f --seed "$(first_seed GCPG)" --hyperparams learning_rate=1e-4
  sweep --algo hahc --env $env --runs "$runs" -f $f --seed "$(first_seed HAHC_MC)" --hyperparams critic=mc learning_rate=5e-4 \
    critic_learning_rate=1e-7
  sweep --algo hahc --env $env --runs "$runs" -f $f --seed "$(first_seed HAHC_B)" --hyperparams critic=expected_sarsa \
    learning_rate=5e-4 critic_learning_rate=1e-7
  sweep --algo gcpg --env $env --runs "$runs" -f $f --seed "$(first_seed GCPG+B)" --hyperparams baseline=True \
    learning_rate=1e-4 baseline_learning_rate=1e-5
  sweep --algo hpg --env $env --runs "$runs" -f $f --seed "$(first_seed HPG+B)" --hyperparams baseline=True \
    learning_rate=1e-3 baseline_learning_rate=1e-5
  sweep --algo hac --env $env --runs "$runs" -f $f --seed "$(first_seed HAC_MC)" --hyperparams critic=mc learning_rate=5e-4 \
    critic_learning_rate=1e-5
  sweep --algo hac --env $env --runs "$runs" -f $f --seed "$(first_seed HAC_B)" --hyperparams critic=td learning_rate=5e-4 \
    critic_learning_rate=1e-5
}

empty_room() {
  local env=sb3_hindsight/EmptyRoom-v0 f=$OUT/emptyroom
  grid_world $env $f ${RUNS_GRID:-10} 1e-3 "HPG GCPG GCPG+B HPG+B HAC_MC HAC_B"
  # Outside R1 (the searches' best): not run as definitive cells yet (CPU time); RUNS_GRID_EXTRA=5 runs them.
  local runs=${RUNS_GRID_EXTRA:-0}
  [ "$runs" -gt 0 ] || return 0
  sweep --algo hpg --env $env --runs "$runs" -f $f --seed 3 --hyperparams baseline=True learning_rate=1e-3 \
    baseline_learning_rate=1e-6 --label HPG+B-baseline1e-6
  sweep --algo hac --env $env --runs "$runs" -f $f --seed 3 --hyperparams critic=mc learning_rate=1e-3 \
    critic_learning_rate=1e-6 --label HAC_MC-critic1e-6
}

four_rooms() {
  # HPG at search_four_rooms's rate
  grid_world sb3_hindsight/FourRooms-v0 $OUT/fourrooms ${RUNS_FOUR:-10} 1e-4 HPG
}

# Batch size 16 (HPG/GCPG family), at the rates of search_bs16 / search_bs16_baselines (bit flipping 8, empty room),
# search_bs16_four_rooms (GCPG, GCPG+B and HPG+B-floor on four rooms) and search_bs16_floor (HPG+B-floor on the bit
# flipping envs). The other cells of bit flipping 16, and HPG and HPG+B on four rooms, were not searched at this batch
# size (CPU time): they take bit flipping 8's rates. On these two envs HPG+B is also run with the original code's
# probability floor (label HPG+B-floor; see definitive_floor).
bs16() {
  local runs=${RUNS_BS16:-10} runs_b=${RUNS_BS16_B:-10}
  local floor_8=${RUNS_BS16_FLOOR_8:-10} floor_16=${RUNS_BS16_FLOOR_16:-8} floor_four=${RUNS_BS16_FLOOR_FOUR:-9}
  # env:results folder:GCPG(+B) policy rate:HPG+B baseline rate:GCPG+B baseline rate:runs of HPG and GCPG:of HPG+B:
  # of GCPG+B:of HPG+B-floor:HPG+B-floor policy rate:first seeds of HPG,GCPG,GCPG+B,HPG+B,HPG+B-floor (after the seeds
  # of a search of that setting; HPG's and HPG+B's policy rate is 1e-3 everywhere)
  local targets="BitFlipping8-v0:bitflip8:1e-3:1e-5:1e-5:$runs:$runs_b:$runs_b:$floor_8:5e-4:3,3,3,3,2
    EmptyRoom-v0:emptyroom:1e-3:1e-5:1e-4:$runs:$runs_b:$runs_b:0:-:3,3,3,3,0
    BitFlipping16-v0:bitflip16:1e-3:1e-5:1e-5:$runs:$runs_b:$runs_b:$floor_16:1e-3:0,0,0,0,2
    FourRooms-v0:fourrooms:5e-4:1e-5:1e-4:$runs:$runs_b:$runs_b:$floor_four:1e-4:0,3,3,0,2"
  local target env folder gcpg_lr hpg_b gcpg_b n runs_hpg_b runs_gcpg_b runs_floor floor_lr seeds
  local s_hpg s_gcpg s_gcpg_b s_hpg_b s_floor
  for target in $targets; do
    IFS=: read -r env folder gcpg_lr hpg_b gcpg_b n runs_hpg_b runs_gcpg_b runs_floor floor_lr seeds <<< "$target"
    IFS=, read -r s_hpg s_gcpg s_gcpg_b s_hpg_b s_floor <<< "$seeds"
    env=sb3_hindsight/$env
    sweep --algo hpg --env $env --batch-size 16 --runs "$n" --seed $s_hpg -f $OUT/$folder --hyperparams learning_rate=1e-3
    sweep --algo gcpg --env $env --batch-size 16 --runs "$n" --seed $s_gcpg -f $OUT/$folder \
      --hyperparams learning_rate=$gcpg_lr
    sweep --algo gcpg --env $env --batch-size 16 --runs "$runs_gcpg_b" --seed $s_gcpg_b -f $OUT/$folder \
      --hyperparams baseline=True learning_rate=$gcpg_lr baseline_learning_rate=$gcpg_b
    [ "$runs_hpg_b" -eq 0 ] || sweep --algo hpg --env $env --batch-size 16 --runs "$runs_hpg_b" --seed $s_hpg_b \
      -f $OUT/$folder --hyperparams baseline=True learning_rate=1e-3 baseline_learning_rate=$hpg_b
    [ "$runs_floor" -eq 0 ] || sweep --algo hpg --env $env --batch-size 16 --runs "$runs_floor" --seed $s_floor \
      -f $OUT/$folder --label HPG+B-floor --hyperparams baseline=True "$FLOOR_POLICY" learning_rate=$floor_lr \
      baseline_learning_rate=$hpg_b
  done
  # Bit flipping 16's HPG+B-floor at a baseline rate below R1, the best of search_bs16_floor: no decline after the peak
  sweep --algo hpg --env sb3_hindsight/BitFlipping16-v0 --batch-size 16 --runs "$floor_16" --seed 2 -f $OUT/bitflip16 \
    --label HPG+B-floor-baseline1e-6 --hyperparams baseline=True "$FLOOR_POLICY" learning_rate=1e-3 \
    baseline_learning_rate=1e-6
}

# ---- learning-rate searches (subsets of the thesis grid R1; 3 seeds per setting; see RESULTS.md) ----
search_bitflip8() {
  # At the definitive budget (2000 batches; Table 4.1's search budget is 4000).
  local env=sb3_hindsight/BitFlipping8-v0 f=benchmarks/results/search/bitflip8 runs=${RUNS_SEARCH:-3} budget=""
  # baseline_learning_rate=5e-4: the configs' default when these runs were made. Without a baseline it changes
  # nothing in training, but it is part of the runs' hash, so the command finds the committed runs.
  sweep --algo hpg --env $env --runs "$runs" -f $f $budget --hyperparams baseline_learning_rate=5e-4 \
    --grid learning_rate=5e-3,1e-3,5e-4
  sweep --algo gcpg --env $env --runs "$runs" -f $f $budget --hyperparams baseline_learning_rate=5e-4 \
    --grid learning_rate=5e-3,1e-3,5e-4,1e-4,5e-5
  sweep --algo hpg --env $env --runs "$runs" -f $f $budget --hyperparams baseline=True learning_rate=1e-3 \
    --grid baseline_learning_rate=1e-3,1e-4,1e-5
  sweep --algo gcpg --env $env --runs "$runs" -f $f $budget --hyperparams baseline=True \
    --grid learning_rate=5e-3,1e-3,5e-4,1e-4 baseline_learning_rate=1e-3,1e-4,1e-5
}

# Batch size 16, at the definitive budget (for bit flipping 8 Table 4.1's search budget is the same; elsewhere
# it is a documented saving). Policy rates first; the baseline rates are searched at the selected policy rate.
search_bs16() {
  local runs=${RUNS_SEARCH:-3}
  for env in ${BS16_ENVS:-sb3_hindsight/BitFlipping8-v0 sb3_hindsight/EmptyRoom-v0}; do
    local f=benchmarks/results/search/$(slug $env)-bs16
    sweep --algo hpg --env $env --batch-size 16 --runs "$runs" -f $f --grid learning_rate=5e-3,1e-3,5e-4
    sweep --algo gcpg --env $env --batch-size 16 --runs "$runs" -f $f --grid learning_rate=5e-3,1e-3,5e-4
  done
}

# HAC and HAHC on bit flipping 8 (actor rate x critic rate; HAHC's critic rates from R3's low end up).
search_actor_critics() {
  local env=sb3_hindsight/BitFlipping8-v0 f=benchmarks/results/search/bitflip8 runs=${RUNS_SEARCH:-3}
  for critic in mc td; do
    sweep --algo hac --env $env --runs "$runs" -f $f --hyperparams critic=$critic \
      --grid learning_rate=1e-3,5e-4,1e-4 critic_learning_rate=1e-3,1e-4,1e-5,1e-6,1e-7
  done
  for critic in mc expected_sarsa; do
    sweep --algo hahc --env $env --runs "$runs" -f $f --hyperparams critic=$critic \
      --grid learning_rate=5e-3,1e-3,5e-4 critic_learning_rate=1e-3,1e-5,1e-6,1e-7
  done
  # Ordinary importance sampling for the Monte-Carlo critic's targets (weighted_critic_targets=False), at 1e-3
  sweep --algo hahc --env $env --runs "$runs" -f $f --label HAHC_MC-ordinary --hyperparams critic=mc \
    weighted_critic_targets=False learning_rate=1e-3 --grid critic_learning_rate=1e-3,1e-4,1e-5,1e-6
  # then, what the critics rank (re-trains 36 runs, 1-4 min each, into a temporary folder):
  #   python benchmarks/greedy_by_distance.py --critic --seeds 0 1 2 --n-batches 2000 --eval-freq 20 \
  #     --windows 0-1000 1000-2000 --out $f/critic_by_distance.md \
  #     --setting "HAHC_MC-critic1e-5: hahc critic=mc learning_rate=1e-3 critic_learning_rate=1e-5" \
  #     --setting "HAHC_MC-ordinary-critic1e-5: hahc critic=mc weighted_critic_targets=False learning_rate=1e-3 critic_learning_rate=1e-5" \
  #     --setting "HAHC_MC-ordinary-critic1e-6: hahc critic=mc weighted_critic_targets=False learning_rate=1e-3 critic_learning_rate=1e-6"
  #   python benchmarks/greedy_by_distance.py --critic --seeds 0 1 2 --n-batches 2000 --eval-freq 20 \
  #     --windows 0-1000 1000-2000 --out $f/critic_by_distance_fast_critics.md \
  #     --setting "HAHC_MC-critic1e-3: hahc critic=mc learning_rate=1e-3 critic_learning_rate=1e-3" \
  #     --setting "HAHC_MC-critic1e-4: hahc critic=mc learning_rate=1e-3 critic_learning_rate=1e-4" \
  #     --setting "HAHC_MC-ordinary-critic1e-4: hahc critic=mc weighted_critic_targets=False learning_rate=1e-3 critic_learning_rate=1e-4"
  #   python benchmarks/greedy_by_distance.py --critic --seeds 0 1 2 --n-batches 2000 --eval-freq 20 \
  #     --windows 0-1000 1000-2000 --out $f/critic_by_distance_controls.md \
  #     --setting "HAC_MC-critic1e-4: hac critic=mc learning_rate=1e-3 critic_learning_rate=1e-4" \
  #     --setting "HAHC_MC-first-critic1e-4: hahc critic=mc correct_first_action=True learning_rate=1e-3 critic_learning_rate=1e-4" \
  #     --setting "HAHC_MC-ordinary-first-critic1e-4: hahc critic=mc weighted_critic_targets=False correct_first_action=True learning_rate=1e-3 critic_learning_rate=1e-4" \
  #     --setting "HAHC_MC-ordinary-first-timescale-critic1e-4: hahc critic=mc weighted_critic_targets=False correct_first_action=True learning_rate=1e-3 critic_learning_rate=1e-4 policy_kwargs=dict(time_scale=1/9)"
  #   python benchmarks/greedy_by_distance.py --critic --seeds 0 1 2 --n-batches 2000 --eval-freq 20 \
  #     --windows 0-1000 1000-2000 --out $f/critic_by_distance_time_input.md \
  #     --setting "HAC_MC-notime-critic1e-4: hac critic=mc learning_rate=1e-3 critic_learning_rate=1e-4 policy_kwargs=dict(time_scale=0)" \
  #     --setting "HAC_MC-timescale-critic1e-4: hac critic=mc learning_rate=1e-3 critic_learning_rate=1e-4 policy_kwargs=dict(time_scale=1/9)"
}

# Empty room: the rates of the variants with a value network of their own (bit flipping 8's do not transfer).
search_empty_room() {
  local env=sb3_hindsight/EmptyRoom-v0 f=benchmarks/results/search/emptyroom runs=${RUNS_SEARCH:-3}
  sweep --algo hpg --env $env --runs "$runs" -f $f --grid learning_rate=5e-3,1e-3,5e-4,1e-4
  sweep --algo gcpg --env $env --runs "$runs" -f $f --grid learning_rate=1e-3,5e-4,1e-4,5e-5
  sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams baseline=True learning_rate=1e-3 \
    --grid baseline_learning_rate=1e-3,1e-4,1e-5,1e-6
  sweep --algo gcpg --env $env --runs "$runs" -f $f --hyperparams baseline=True \
    --grid learning_rate=1e-3,5e-4,1e-4,5e-5 baseline_learning_rate=1e-3,1e-4,1e-5
  # A baseline that never moves from its near-zero initial output: GCPG up to that output (see RESULTS.md).
  sweep --algo gcpg --env $env --runs "$runs" -f $f --label GCPG+B-frozen --hyperparams baseline=True learning_rate=5e-4 \
    baseline_learning_rate=0
  for critic in mc td; do
    sweep --algo hac --env $env --runs "$runs" -f $f --hyperparams critic=$critic \
      --grid learning_rate=1e-3,5e-4 critic_learning_rate=1e-4,1e-5,1e-6
  done
  # HAHC_MC's critic rate above the definitive rows' 1e-7 (at their 5e-4), with the weighted and the ordinary targets
  sweep --algo hahc --env $env --runs "$runs" -f $f --hyperparams critic=mc learning_rate=5e-4 \
    --grid critic_learning_rate=1e-5,1e-6
  sweep --algo hahc --env $env --runs "$runs" -f $f --label HAHC_MC-ordinary --hyperparams critic=mc \
    weighted_critic_targets=False learning_rate=5e-4 --grid critic_learning_rate=1e-4,1e-5,1e-6
  # Every achieved goal (max_active_goals=None) instead of the thesis tables' 8 per episode, at the definitive rows'
  # settings, seeds 0-9 (an episode of 32 steps can achieve up to 32 goals)
  local all_goals=benchmarks/results/search/emptyroom-allgoals
  sweep --algo hpg --env $env --runs ${RUNS_ALL_GOALS:-10} -f $all_goals --label HPG-allgoals \
    --hyperparams learning_rate=1e-3 max_active_goals=None
  for critic in mc:HAHC_MC expected_sarsa:HAHC_B; do
    sweep --algo hahc --env $env --runs ${RUNS_ALL_GOALS:-10} -f $all_goals --label ${critic##*:}-allgoals \
      --hyperparams critic=${critic%%:*} learning_rate=5e-4 critic_learning_rate=1e-7 max_active_goals=None
  done
  sweep --algo hac --env $env --runs ${RUNS_ALL_GOALS:-10} -f $all_goals --label HAC_MC-floor-allgoals \
    --hyperparams critic=mc "$FLOOR_POLICY" learning_rate=1e-3 critic_learning_rate=1e-5 max_active_goals=None
  sweep --algo hac --env $env --runs ${RUNS_ALL_GOALS:-10} -f $all_goals --label HAC_B-floor-allgoals \
    --hyperparams critic=td "$FLOOR_POLICY" learning_rate=1e-3 critic_learning_rate=1e-5 max_active_goals=None
  sweep --algo hpg --env $env --runs ${RUNS_ALL_GOALS:-10} -f $all_goals --label HPG+B-floor-allgoals \
    --hyperparams baseline=True "$FLOOR_POLICY" learning_rate=1e-3 baseline_learning_rate=1e-5 max_active_goals=None
}

# Four rooms, HPG's policy rate (the other estimators take empty room's rates), and HPG+B-floor's.
search_four_rooms() {
  local env=sb3_hindsight/FourRooms-v0 f=benchmarks/results/search/fourrooms runs=${RUNS_SEARCH:-3}
  sweep --algo hpg --env $env --runs "$runs" -f $f --grid learning_rate=1e-3,5e-4,1e-4,5e-5
  # and HPG+B-floor's, at the baseline rate of empty room's search
  sweep --algo hpg --env $env --runs "$runs" -f $f --label HPG+B-floor --hyperparams baseline=True "$FLOOR_POLICY" \
    baseline_learning_rate=1e-5 --grid learning_rate=1e-3,1e-4
  # and its baseline rate around 1e-5 at the selected 1e-3 (two of the 10 definitive runs never take off)
  sweep --algo hpg --env $env --runs "$runs" -f $f --label HPG+B-floor --hyperparams baseline=True "$FLOOR_POLICY" \
    learning_rate=1e-3 --grid baseline_learning_rate=1e-4,1e-6
  # Seeds 3-13 with the baseline frozen at its near-zero initial output (seeds 3 and 5 never take off in definitive/),
  # and HPG at 1e-3 on the same seeds: is it the baseline?
  f=benchmarks/results/search/fourrooms-takeoff
  sweep --algo hpg --env $env --seed 3 --runs 11 -f $f --label HPG+B-floor-frozen --hyperparams baseline=True \
    "$FLOOR_POLICY" learning_rate=1e-3 baseline_learning_rate=0
  sweep --algo hpg --env $env --seed 3 --runs 11 -f $f --hyperparams learning_rate=1e-3
  # Is it the baseline? Its network draws from torch's generator after the actor's, so the same seed samples other
  # actions: the baseline replaced by constants (b = 0 makes the update exactly HPG's), and HPG with the floor on more
  # seeds
  script benchmarks/constant_baseline.py -f $f/constant-baseline --values 0 --seeds $(seq 3 37)
  script benchmarks/constant_baseline.py -f $f/constant-baseline --values -0.015 0.015 --seeds 3 4
  sweep --algo hpg --env $env --seed 3 --runs 23 -f $f --label HPG-floor --hyperparams "$FLOOR_POLICY" learning_rate=1e-3
  # It is the generator's state: HPG-floor from the state HPG+B-floor's construction leaves, and from fresh streams
  script benchmarks/generator_state.py -f $f/generator-state --modes critic-state --seeds 14 15 16 18
  script benchmarks/generator_state.py -f $f/generator-state --modes reseeded --seeds $(seq 14 37)
  # then: python benchmarks/policy_entropy.py $f --env $env --out $f/policy_entropy.md (reads the runs' model.zip,
  # which the committed folder leaves out: run these two sweeps with -f on a new folder and point it there)
  # Every achieved goal (max_active_goals=None) instead of the thesis tables' 8 per episode: HPG and HAHC, and HAC
  # and HPG+B with the floor, at the definitive rows' settings, seeds 0-4 (HPG+B-floor, whose runs can collapse: 0-9)
  f=benchmarks/results/search/fourrooms-allgoals
  sweep --algo hpg --env $env --runs ${RUNS_ALL_GOALS:-5} -f $f --label HPG-allgoals \
    --hyperparams learning_rate=1e-4 max_active_goals=None
  sweep --algo hahc --env $env --runs ${RUNS_ALL_GOALS:-5} -f $f --label HAHC_MC-allgoals \
    --hyperparams critic=mc learning_rate=5e-4 critic_learning_rate=1e-7 max_active_goals=None
  sweep --algo hac --env $env --runs ${RUNS_ALL_GOALS:-5} -f $f --label HAC_MC-floor-allgoals \
    --hyperparams critic=mc "$FLOOR_POLICY" learning_rate=1e-3 critic_learning_rate=1e-5 max_active_goals=None
  sweep --algo hac --env $env --runs ${RUNS_ALL_GOALS:-5} -f $f --label HAC_B-floor-allgoals \
    --hyperparams critic=td "$FLOOR_POLICY" learning_rate=1e-3 critic_learning_rate=1e-5 max_active_goals=None
  sweep --algo hahc --env $env --runs ${RUNS_ALL_GOALS:-5} -f $f --label HAHC_B-allgoals \
    --hyperparams critic=expected_sarsa learning_rate=5e-4 critic_learning_rate=1e-7 max_active_goals=None
  sweep --algo hpg --env $env --runs ${RUNS_ALL_GOALS:-10} -f $f --label HPG+B-floor-allgoals \
    --hyperparams baseline=True "$FLOOR_POLICY" learning_rate=1e-3 baseline_learning_rate=1e-5 max_active_goals=None
}

# Four rooms at batch size 16 (3 seeds): GCPG's policy rate (at bit flipping 8's 1e-3 it scored 3.95 against the
# thesis's 6.12)
search_bs16_four_rooms() {
  local env=sb3_hindsight/FourRooms-v0 f=benchmarks/results/search/fourrooms-bs16 runs=${RUNS_SEARCH:-3}
  sweep --algo gcpg --env $env --batch-size 16 --runs "$runs" -f $f --grid learning_rate=5e-3,1e-3,5e-4,1e-4
  # GCPG+B's baseline rate at the selected 5e-4 (selects 1e-4)
  sweep --algo gcpg --env $env --batch-size 16 --runs "$runs" -f $f --hyperparams baseline=True learning_rate=5e-4 \
    --grid baseline_learning_rate=1e-3,1e-4,1e-5
  # HPG+B-floor's policy rate at bit flipping 8's baseline 1e-5, 2 seeds (15-20 min per run; definitive/ runs 1e-3 from
  # seed 2 on)
  sweep --algo hpg --env $env --batch-size 16 --runs ${RUNS_SEARCH_FLOOR_FOUR:-2} -f $f --label HPG+B-floor \
    --hyperparams baseline=True "$FLOOR_POLICY" baseline_learning_rate=1e-5 --grid learning_rate=1e-3,5e-4,1e-4
}

# Batch size 16: HPG+B-floor's policy rate on the bit flipping envs at bit flipping 8's baseline 1e-5, then the
# baseline rate on them and four rooms, 2 seeds (bit flipping 16: 8-15 min per run, four rooms 13-16; definitive/ runs
# the selected settings from seed 2 on)
search_bs16_floor() {
  local env
  for env in sb3_hindsight/BitFlipping8-v0 sb3_hindsight/BitFlipping16-v0; do
    sweep --algo hpg --env $env --batch-size 16 --runs ${RUNS_SEARCH_FLOOR_BS16:-2} \
      -f benchmarks/results/search/$(slug $env)-bs16 --label HPG+B-floor --hyperparams baseline=True "$FLOOR_POLICY" \
      baseline_learning_rate=1e-5 --grid learning_rate=1e-3,5e-4,1e-4
  done
  # the baseline rate around 1e-5 at the selected policy rate (bit flipping 8: 5e-4, 16: 1e-3)
  local target
  for target in BitFlipping8-v0:5e-4 BitFlipping16-v0:1e-3; do
    env=sb3_hindsight/${target%%:*}
    sweep --algo hpg --env $env --batch-size 16 --runs ${RUNS_SEARCH_FLOOR_BS16:-2} \
      -f benchmarks/results/search/$(slug $env)-bs16 --label HPG+B-floor --hyperparams baseline=True "$FLOOR_POLICY" \
      learning_rate=${target##*:} --grid baseline_learning_rate=1e-4,1e-6
  done
  # bit flipping 16 without the floor at that slower baseline (HPG+B at 1e-5 collapses without it)
  sweep --algo hpg --env sb3_hindsight/BitFlipping16-v0 --batch-size 16 --runs ${RUNS_SEARCH_FLOOR_BS16:-2} \
    -f benchmarks/results/search/bitflipping16-bs16 --hyperparams baseline=True learning_rate=1e-3 baseline_learning_rate=1e-6
  # four rooms at search_bs16_four_rooms's policy rate 1e-4: the slower baseline only (15 min per run)
  sweep --algo hpg --env sb3_hindsight/FourRooms-v0 --batch-size 16 --runs ${RUNS_SEARCH_FLOOR_BS16:-2} \
    -f benchmarks/results/search/fourrooms-bs16 --label HPG+B-floor --hyperparams baseline=True "$FLOOR_POLICY" \
    learning_rate=1e-4 baseline_learning_rate=1e-6
}

# HPG+B's policy rate: search_bitflip8 and search_empty_room fixed it at HPG's 1e-3 and searched the baseline's alone.
search_hpgb_policy_rate() {
  local runs=${RUNS_SEARCH:-3}
  for target in sb3_hindsight/BitFlipping8-v0:bitflip8 sb3_hindsight/EmptyRoom-v0:emptyroom; do
    sweep --algo hpg --env ${target%%:*} --runs "$runs" -f benchmarks/results/search/${target##*:} \
      --hyperparams baseline=True --grid learning_rate=5e-4,1e-4 baseline_learning_rate=1e-3,1e-4,1e-5
  done
}

# The original HPG code's probability floor, log(pi + 1e-12) (policy_kwargs probability_floor; see RESULTS.md): the
# estimators with a value network, searched again with it (their rates without it do not carry over). -floor labels.
FLOOR_POLICY="policy_kwargs=\"dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal',"
FLOOR_POLICY+=" probability_floor=1e-12)\""
search_floor() {
  local runs=${RUNS_SEARCH:-3}
  for target in ${FLOOR_SEARCH_ENVS:-sb3_hindsight/BitFlipping8-v0:bitflip8 sb3_hindsight/EmptyRoom-v0:emptyroom}; do
    local env=${target%%:*} f=benchmarks/results/search/${target##*:}-floor
    sweep --algo hpg --env $env --runs "$runs" -f $f --label HPG+B-floor --hyperparams baseline=True "$FLOOR_POLICY" \
      --grid learning_rate=1e-3,5e-4 baseline_learning_rate=1e-3,1e-4,1e-5
    for critic in mc td; do
      local label=HAC_MC-floor; [ $critic = mc ] || label=HAC_B-floor
      sweep --algo hac --env $env --runs "$runs" -f $f --label $label --hyperparams critic=$critic "$FLOOR_POLICY" \
        --grid learning_rate=1e-3,5e-4 critic_learning_rate=1e-3,1e-4,1e-5
    done
  done
}

# Bit flipping 16, the estimators with a value network (with the floor): critic rates around the ones bit flipping 8
# selected, 2 seeds per setting (CPU time).
search_bitflip16_floor() {
  local env=sb3_hindsight/BitFlipping16-v0 f=benchmarks/results/search/bitflip16-floor runs=${RUNS_SEARCH_16:-2}
  sweep --algo hac --env $env --runs "$runs" -f $f --label HAC_MC-floor --hyperparams critic=mc "$FLOOR_POLICY" \
    learning_rate=5e-4 --grid critic_learning_rate=1e-4,1e-5,1e-6
  sweep --algo hac --env $env --runs "$runs" -f $f --label HAC_B-floor --hyperparams critic=td "$FLOOR_POLICY" \
    learning_rate=5e-4 --grid critic_learning_rate=1e-4,1e-5,1e-6
  sweep --algo hahc --env $env --runs "$runs" -f $f --label HAHC_MC-floor --hyperparams critic=mc "$FLOOR_POLICY" \
    learning_rate=5e-4 --grid critic_learning_rate=1e-5,1e-6,1e-7
  sweep --algo hahc --env $env --runs "$runs" -f $f --label HAHC_B-floor --hyperparams critic=expected_sarsa \
    "$FLOOR_POLICY" learning_rate=1e-3 --grid critic_learning_rate=1e-5,1e-6,1e-7
  # HAHC_MC's policy rate: at 5e-4 its runs reach 4-5 within 1500 batches and then fall back (bit flipping 8's rate)
  sweep --algo hahc --env $env --runs "$runs" -f $f --label HAHC_MC-floor --hyperparams critic=mc "$FLOOR_POLICY" \
    learning_rate=1e-4 --grid critic_learning_rate=1e-5,1e-6
  # ... and around the selection (policy / critic rate): a slower critic at 1e-4, a slower policy
  local rates critic label lr critic_lr
  for rates in 1e-4:1e-7 5e-5:1e-6 5e-5:1e-7; do
    sweep --algo hahc --env $env --runs "$runs" -f $f --label HAHC_MC-floor --hyperparams critic=mc "$FLOOR_POLICY" \
      learning_rate=${rates%%:*} critic_learning_rate=${rates##*:}
  done
  # A critic that never moves from its near-zero initial output (the actor's advantage is then w * r_{t+1}(g))
  sweep --algo hahc --env $env --runs "$runs" -f $f --label HAHC_MC-floor-frozen --hyperparams critic=mc "$FLOOR_POLICY" \
    learning_rate=1e-4 critic_learning_rate=0
  # Ordinary importance sampling for the critic's targets (weighted_critic_targets=False, unbiased for each state),
  # and with the state's own action corrected too
  sweep --algo hahc --env $env --runs "$runs" -f $f --label HAHC_MC-floor-ordinary --hyperparams critic=mc \
    weighted_critic_targets=False "$FLOOR_POLICY" learning_rate=1e-4 --grid critic_learning_rate=1e-5,5e-6,1e-6,5e-7
  sweep --algo hahc --env $env --runs "$runs" -f $f --label HAHC_MC-floor-ordinary-first --hyperparams critic=mc \
    weighted_critic_targets=False correct_first_action=True "$FLOOR_POLICY" learning_rate=1e-4 critic_learning_rate=1e-6
  # The critic's time input scaled to [1/16, 1] instead of the raw 1-based step (seed 0 only)
  local time_scaled="policy_kwargs=\"dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal',"
  time_scaled+=" probability_floor=1e-12, time_scale=1/16)\""
  sweep --algo hahc --env $env --runs 1 -f $f --label HAHC_MC-floor-timescale --hyperparams critic=mc "$time_scaled" \
    learning_rate=1e-4 --grid critic_learning_rate=1e-5,1e-6
  # Every achieved goal (max_active_goals=None, the original HPG code's setting for bit flipping) instead of the
  # thesis tables' 8 per episode: HPG, HPG+B and the actor-critics (floor) at their definitive rates, seeds 0-4
  local all_goals=benchmarks/results/search/bitflip16-allgoals
  sweep --algo hahc --env $env --runs 5 -f $all_goals --label HAHC_MC-floor-allgoals --hyperparams critic=mc \
    "$FLOOR_POLICY" learning_rate=1e-4 critic_learning_rate=1e-7 max_active_goals=None
  sweep --algo hpg --env $env --runs 5 -f $all_goals --label HPG-allgoals --hyperparams learning_rate=1e-3 \
    max_active_goals=None
  sweep --algo hac --env $env --runs 5 -f $all_goals --label HAC_B-floor-allgoals --hyperparams critic=td \
    "$FLOOR_POLICY" learning_rate=5e-4 critic_learning_rate=1e-4 max_active_goals=None
  sweep --algo hac --env $env --runs 5 -f $all_goals --label HAC_MC-floor-allgoals --hyperparams critic=mc \
    "$FLOOR_POLICY" learning_rate=1e-4 critic_learning_rate=1e-5 max_active_goals=None
  sweep --algo hahc --env $env --runs 5 -f $all_goals --label HAHC_B-floor-allgoals --hyperparams \
    critic=expected_sarsa "$FLOOR_POLICY" learning_rate=1e-4 critic_learning_rate=1e-7 max_active_goals=None
  sweep --algo hpg --env $env --runs 5 -f $all_goals --label HPG+B-floor-allgoals --hyperparams baseline=True \
    "$FLOOR_POLICY" learning_rate=5e-4 baseline_learning_rate=1e-5 max_active_goals=None
  # HAHC_MC-floor's slower actor 5e-5, and HPG+B-floor at 16 bits' own baseline rate 1e-4 (the definitive row's)
  sweep --algo hahc --env $env --runs 5 -f $all_goals --label HAHC_MC-floor-allgoals --hyperparams critic=mc \
    "$FLOOR_POLICY" learning_rate=5e-5 critic_learning_rate=1e-7 max_active_goals=None
  sweep --algo hpg --env $env --runs 10 -f $all_goals --label HPG+B-floor-allgoals --hyperparams baseline=True \
    "$FLOOR_POLICY" learning_rate=5e-4 baseline_learning_rate=1e-4 max_active_goals=None
  # Eq. 3.10 as the thesis prints it (one target per goal and step, shared by the episodes; an experiment's subclass)
  script benchmarks/eq310_as_printed.py -f $f --seeds $(seq 0 $((runs - 1))) --critic-rates 1e-4 1e-5 1e-6
  # then (trains its own four runs, ~15 min): python benchmarks/critic_signal.py --env $env --seed 0 \
  #   --out $f/critic_signal.md --setting "frozen: learning_rate=1e-4 critic_learning_rate=0" \
  #   --setting "weighted 1e-6: learning_rate=1e-4 critic_learning_rate=1e-6" \
  #   --setting "ordinary 1e-6: learning_rate=1e-4 critic_learning_rate=1e-6 weighted_critic_targets=False" \
  #   --setting "weighted 1e-5: learning_rate=1e-4 critic_learning_rate=1e-5"
  # HAC's policy rate at the selected critic rates (the same rise and fall as HAHC_MC's at 5e-4), and HAC_B's critic
  # rate beyond the edge of the grid above and between its values (the rest of R1 from 1e-3 to 1e-5)
  for rates in mc:HAC_MC:1e-4:1e-5 td:HAC_B:1e-4:1e-4 td:HAC_B:5e-4:1e-3 td:HAC_B:1e-3:1e-4 td:HAC_B:5e-4:5e-4 \
    td:HAC_B:5e-4:5e-5; do
    IFS=: read -r critic label lr critic_lr <<< "$rates"
    sweep --algo hac --env $env --runs "$runs" -f $f --label $label-floor --hyperparams critic=$critic "$FLOOR_POLICY" \
      learning_rate=$lr critic_learning_rate=$critic_lr
  done
  # HPG+B-floor's and HAHC_B-floor's policy rates at bit flipping 8's 5e-4 / 1e-3 (HAHC_B-floor's 1e-3 seeds 0-1 are the
  # critic search's, same run hash): HPG+B-floor keeps 5e-4, HAHC_B-floor selects 1e-4
  sweep --algo hpg --env $env --runs "$runs" -f $f --label HPG+B-floor --hyperparams baseline=True "$FLOOR_POLICY" \
    baseline_learning_rate=1e-5 --grid learning_rate=1e-3,5e-4,1e-4
  # and HPG+B-floor's baseline rate at the selected 5e-4 (1e-5 is in the sweep above): 1e-4, not bit flipping 8's 1e-5
  sweep --algo hpg --env $env --runs "$runs" -f $f --label HPG+B-floor --hyperparams baseline=True "$FLOOR_POLICY" \
    learning_rate=5e-4 --grid baseline_learning_rate=1e-3,1e-4,5e-5
  sweep --algo hahc --env $env --runs "$runs" -f $f --label HAHC_B-floor --hyperparams critic=expected_sarsa \
    "$FLOOR_POLICY" critic_learning_rate=1e-7 --grid learning_rate=1e-3,5e-4,1e-4
}

# Definitive -floor rows at search_floor's selections (bit flipping 8's reused for 16 bits, empty room's for four
# rooms), and bit flipping 8's HPG+B-floor and HAC-floor rows at the original code's 5000-batch budget too.
definitive_floor() {
  local runs=${RUNS_FLOOR:-10} other=${RUNS_FLOOR_16:-8} hahc_16=${RUNS_HAHC_FLOOR_16:-8} target env folder lr mc_lr n mc_rate
  local td_rate seeds
  local s_hpg_b s_mc s_td
  # env:results folder:policy rate:HAC_MC's policy rate:runs:HAC_MC critic rate:HAC_B critic rate:first seeds of
  # HPG+B-floor,HAC_MC-floor,HAC_B-floor (after the seeds of a search of that setting)
  for target in BitFlipping8-v0:bitflip8:5e-4:5e-4:$runs:1e-5:1e-5:3,3,3 \
    EmptyRoom-v0:emptyroom:1e-3:1e-3:$runs:1e-5:1e-5:3,3,3 BitFlipping16-v0:bitflip16:5e-4:1e-4:$other:1e-5:1e-4:2,2,2 \
    FourRooms-v0:fourrooms:1e-3:1e-3:${RUNS_FLOOR_FOUR:-10}:1e-5:1e-5:3,0,0; do
    IFS=: read -r env folder lr mc_lr n mc_rate td_rate seeds <<< "$target"
    IFS=, read -r s_hpg_b s_mc s_td <<< "$seeds"
    env=sb3_hindsight/$env
    sweep --algo hpg --env $env --runs $n --seed $s_hpg_b -f $OUT/$folder --label HPG+B-floor --hyperparams baseline=True \
      "$FLOOR_POLICY" learning_rate=$lr baseline_learning_rate=1e-5
    sweep --algo hac --env $env --runs $n --seed $s_mc -f $OUT/$folder --label HAC_MC-floor --hyperparams critic=mc \
      "$FLOOR_POLICY" learning_rate=$mc_lr critic_learning_rate=$mc_rate
    sweep --algo hac --env $env --runs $n --seed $s_td -f $OUT/$folder --label HAC_B-floor --hyperparams critic=td \
      "$FLOOR_POLICY" learning_rate=$lr critic_learning_rate=$td_rate
  done
  local b5000="--runs ${RUNS_B5000:-10} --seed 3 -f $OUT/bitflip8-b5000 --n-batches 5000 --eval-freq 50"
  sweep --algo hpg --env sb3_hindsight/BitFlipping8-v0 $b5000 --label HPG+B-floor-b5000 \
    --hyperparams baseline=True "$FLOOR_POLICY" learning_rate=5e-4 baseline_learning_rate=1e-5
  sweep --algo hac --env sb3_hindsight/BitFlipping8-v0 $b5000 --label HAC_MC-floor-b5000 \
    --hyperparams critic=mc "$FLOOR_POLICY" learning_rate=5e-4 critic_learning_rate=1e-5
  sweep --algo hac --env sb3_hindsight/BitFlipping8-v0 $b5000 --label HAC_B-floor-b5000 \
    --hyperparams critic=td "$FLOOR_POLICY" learning_rate=5e-4 critic_learning_rate=1e-5
  # HAHC on bit flipping 16 with the floor, at search_bitflip16_floor's rates
  sweep --algo hahc --env sb3_hindsight/BitFlipping16-v0 --runs $hahc_16 --seed 2 -f $OUT/bitflip16 --label HAHC_MC-floor \
    --hyperparams critic=mc "$FLOOR_POLICY" learning_rate=1e-4 critic_learning_rate=1e-7
  sweep --algo hahc --env sb3_hindsight/BitFlipping16-v0 --runs $hahc_16 --seed 2 -f $OUT/bitflip16 \
    --label HAHC_MC-floor-ordinary \
    --hyperparams critic=mc weighted_critic_targets=False "$FLOOR_POLICY" learning_rate=1e-4 critic_learning_rate=1e-6
  sweep --algo hahc --env sb3_hindsight/BitFlipping16-v0 --runs $hahc_16 --seed 2 -f $OUT/bitflip16 --label HAHC_B-floor \
    --hyperparams critic=expected_sarsa "$FLOOR_POLICY" learning_rate=1e-4 critic_learning_rate=1e-7
  # HPG+B-floor on bit flipping 16 at the baseline rate search_bitflip16_floor selected, 1e-4 (bit flipping 8's 1e-5,
  # in the loop above, is its other setting); seeds from 2, after the search's 0-1
  sweep --algo hpg --env sb3_hindsight/BitFlipping16-v0 --runs ${RUNS_FLOOR_16_BASELINE:-8} --seed 2 -f $OUT/bitflip16 \
    --label HPG+B-floor --hyperparams baseline=True "$FLOOR_POLICY" learning_rate=5e-4 baseline_learning_rate=1e-4
}

# FetchPush and Ms. Pac-man at a REDUCED budget (CPU): 1000 of the thesis's 40000 batches at batch size 2 and 600
# of 12500 at batch size 16, 21 evaluations (every 50 / 30 batches) of 64 / 60 episodes instead of 101 of 512 /
# 240, two runs per cell instead of 10. The full-budget commands (GPU machine) are in benchmarks/large_envs.py's
# docstring.
large_envs_reduced() {
  local runs=${RUNS_LARGE:-2} budget budgets="2:1000:50 16:600:30" batch_size n_batches eval_freq
  for budget in $budgets; do
    IFS=: read -r batch_size n_batches eval_freq <<< "$budget"
    for algo in hpg gcpg; do
      sweep --algo $algo --env sb3_hindsight/FetchPushDiscrete-v0 --batch-size $batch_size --runs "$runs" \
        -f benchmarks/results/reduced/fetchpush --n-batches $n_batches --eval-freq $eval_freq --eval-episodes 64
      sweep --algo $algo --env sb3_hindsight/MsPacmanGoal-v0 --batch-size $batch_size --runs "$runs" \
        -f benchmarks/results/reduced/mspacman --n-batches $n_batches --eval-freq $eval_freq --eval-episodes 60
    done
  done
  # FetchPush at batch size 2: the thesis's whole training budget (40000 batches, an evaluation every 400) fits a CPU,
  # 1.3-1.8 h per run on one core with 64 greedy episodes per evaluation instead of the thesis's 512.
  for algo in hpg gcpg; do
    sweep --algo $algo --env sb3_hindsight/FetchPushDiscrete-v0 --batch-size 2 --runs "${RUNS_LARGE_FULL:-2}" \
      -f benchmarks/results/reduced/fetchpush-b40000 --eval-episodes 64
  done
  # Ms. Pac-man at batch size 2: the thesis's whole protocol (40000 batches, 101 evaluations of 240 episodes) but fewer
  # runs (HPG seeds 0-1, GCPG seed 0), at the configs' rate; 2.4-2.8 h per run on one core (a stopped run continues
  # from its checkpoint).
  sweep --algo hpg --env sb3_hindsight/MsPacmanGoal-v0 --batch-size 2 --runs "${RUNS_PACMAN_FULL:-2}" \
    -f benchmarks/results/reduced/mspacman-b40000
  sweep --algo gcpg --env sb3_hindsight/MsPacmanGoal-v0 --batch-size 2 --runs "${RUNS_PACMAN_FULL:-1}" \
    -f benchmarks/results/reduced/mspacman-b40000
  # FetchPush at batch size 16, HPG at R2's largest rate for 1500 of 12500 batches (seed 0; see RESULTS.md)
  sweep --algo hpg --env sb3_hindsight/FetchPushDiscrete-v0 --batch-size 16 --runs 1 --n-batches 1500 \
    --eval-episodes 64 --hyperparams learning_rate=1e-4 -f benchmarks/results/search/fetchpush-bs16-b1500
  # FetchPush at batch size 16, HPG and GCPG at 1e-4 for 4000 of 12500 batches (seeds 0-1; 1.3-1.9 h per run on one
  # core)
  sweep --algo hpg --env sb3_hindsight/FetchPushDiscrete-v0 --batch-size 16 --runs 2 --n-batches 4000 \
    --eval-episodes 64 --hyperparams learning_rate=1e-4 -f benchmarks/results/reduced/fetchpush-bs16-b4000
  sweep --algo gcpg --env sb3_hindsight/FetchPushDiscrete-v0 --batch-size 16 --runs 2 --n-batches 4000 \
    --eval-episodes 64 --hyperparams learning_rate=1e-4 -f benchmarks/results/reduced/fetchpush-bs16-b4000
  # Ms. Pac-man at batch size 16, HPG at 1e-4 at the reduced budget above (600 batches, seeds 0-1; about 30 minutes per run)
  sweep --algo hpg --env sb3_hindsight/MsPacmanGoal-v0 --batch-size 16 --runs 2 --n-batches 600 --eval-freq 30 \
    --eval-episodes 60 --hyperparams learning_rate=1e-4 -f benchmarks/results/search/mspacman-bs16-lr1e-4
  # Ms. Pac-man at batch size 16, HPG and GCPG at the configs' rate for 2000 of 12500 batches (seeds 0-1; 1-2.6 h
  # per run on one core)
  for algo in hpg gcpg; do
    sweep --algo $algo --env sb3_hindsight/MsPacmanGoal-v0 --batch-size 16 --runs 2 --n-batches 2000 --eval-freq 125 \
      --eval-episodes 60 -f benchmarks/results/reduced/mspacman-bs16-b2000
  done
  # The same HPG runs without the thesis's cap of 3 active goals per episode (every achieved goal; 1.3-1.8 h per run)
  sweep --algo hpg --env sb3_hindsight/MsPacmanGoal-v0 --batch-size 16 --runs 2 --n-batches 2000 --eval-freq 125 \
    --eval-episodes 60 -f benchmarks/results/search/mspacman-bs16-allgoals --label HPG-allgoals \
    --hyperparams max_active_goals=None
  # FetchPush at batch size 2, HPG at both extremes of R2 (seed 0; the thesis's search picked an extreme, ours is R2's middle)
  sweep --algo hpg --env sb3_hindsight/FetchPushDiscrete-v0 --batch-size 2 --runs 1 --grid learning_rate=1e-5,5e-5,1e-4 \
    -f benchmarks/results/search/fetchpush-b40000 --eval-episodes 64
}

# Batch size 16, baselines: at the policy rate the search above selected (1e-3 for HPG and GCPG on both envs).
search_bs16_baselines() {
  local runs=${RUNS_SEARCH:-3}
  for env in ${BS16_ENVS:-sb3_hindsight/BitFlipping8-v0 sb3_hindsight/EmptyRoom-v0}; do
    local f=benchmarks/results/search/$(slug $env)-bs16
    sweep --algo hpg --env $env --batch-size 16 --runs "$runs" -f $f --hyperparams baseline=True learning_rate=1e-3 \
      --grid baseline_learning_rate=1e-3,1e-4,1e-5
    sweep --algo gcpg --env $env --batch-size 16 --runs "$runs" -f $f --hyperparams baseline=True learning_rate=1e-3 \
      --grid baseline_learning_rate=1e-3,1e-4,1e-5
  done
}

# Bit flipping 8 at batch size 2 with the original HPG code's budget for this cell (its example config: 5000
# batches, an evaluation every 50) instead of Table 4.1's 2000 / 20: the thesis's numbers for this cell match this
# budget (see RESULTS.md). Labels end in -b5000, so the reports and tables keep them apart from the Table 4.1 rows.
bitflip8_b5000() {
  local env=sb3_hindsight/BitFlipping8-v0 f=$OUT/bitflip8-b5000 runs=${RUNS_B5000:-10}
  local budget="--n-batches 5000 --eval-freq 50"
  sweep --algo hpg --env $env --runs "$runs" -f $f $budget --hyperparams learning_rate=1e-3 --label HPG-b5000
  sweep --algo gcpg --env $env --runs "$runs" -f $f $budget --hyperparams learning_rate=5e-4 --label GCPG-b5000
  sweep --algo hpg --env $env --runs "$runs" --seed 3 -f $f $budget --label HPG+B-b5000 \
    --hyperparams baseline=True learning_rate=1e-3 baseline_learning_rate=1e-5
  sweep --algo gcpg --env $env --runs "$runs" --seed 3 -f $f $budget --label GCPG+B-b5000 \
    --hyperparams baseline=True learning_rate=5e-4 baseline_learning_rate=1e-4
  sweep --algo hac --env $env --runs "$runs" --seed 3 -f $f $budget --label HAC_MC-b5000 \
    --hyperparams critic=mc learning_rate=5e-4 critic_learning_rate=1e-5
  sweep --algo hac --env $env --runs "$runs" --seed 3 -f $f $budget --label HAC_B-b5000 \
    --hyperparams critic=td learning_rate=5e-4 critic_learning_rate=1e-5
  sweep --algo hahc --env $env --runs "$runs" --seed 3 -f $f $budget --label HAHC_MC-b5000 \
    --hyperparams critic=mc learning_rate=1e-3 critic_learning_rate=1e-7
  sweep --algo hahc --env $env --runs "$runs" --seed 3 -f $f $budget --label HAHC_B-b5000 \
    --hyperparams critic=expected_sarsa learning_rate=1e-3 critic_learning_rate=1e-6
  # HAC at the critic rate of the -critic1e-6 rows: whether the slower critic stops the decline after the peak
  sweep --algo hac --env $env --runs "$runs" --seed 3 -f $f $budget --label HAC_MC-critic1e-6-b5000 \
    --hyperparams critic=mc learning_rate=1e-3 critic_learning_rate=1e-6
  sweep --algo hac --env $env --runs "$runs" --seed 3 -f $f $budget --label HAC_B-critic1e-6-b5000 \
    --hyperparams critic=td learning_rate=1e-3 critic_learning_rate=1e-6
  # then (re-trains 50 runs, ~1 min each, into a temporary folder, checking them against the committed ones; seeds 0-2
  # of the cells a search ran are not committed here, so those runs go unchecked):
  #   python benchmarks/greedy_by_distance.py --seeds $(seq 0 9) --compare $f --out $f/greedy_by_distance.md \
  #     --setting "HPG-b5000: hpg learning_rate=1e-3" \
  #     --setting "HAC_MC-frozen-critic-b5000: hac critic=mc learning_rate=1e-3 critic_learning_rate=0" \
  #     --setting "HAC_MC-critic1e-6-b5000: hac critic=mc learning_rate=1e-3 critic_learning_rate=1e-6" \
  #     --setting "HAC_MC-b5000: hac critic=mc learning_rate=5e-4 critic_learning_rate=1e-5" \
  #     --setting "HAHC_MC-b5000: hahc critic=mc learning_rate=1e-3 critic_learning_rate=1e-7"
  # and, with the critic's one-step advantages (9 runs):
  #   python benchmarks/greedy_by_distance.py --critic --seeds 0 1 2 --compare $f --out $f/critic_by_distance.md \
  #     --setting "HAC_MC-frozen-critic-b5000: hac critic=mc learning_rate=1e-3 critic_learning_rate=0" \
  #     --setting "HAC_MC-critic1e-6-b5000: hac critic=mc learning_rate=1e-3 critic_learning_rate=1e-6" \
  #     --setting "HAC_MC-b5000: hac critic=mc learning_rate=5e-4 critic_learning_rate=1e-5"
}

# The reference row: SB3's DQN + HerReplayBuffer under the same protocol and budgets (benchmarks/dqn_her.py).
dqn_her() {
  local f=benchmarks/results/dqn_her
  script benchmarks/dqn_her.py --env sb3_hindsight/BitFlipping8-v0 --seeds $(seq 0 9) --n-batches 2000 --eval-freq 20 -f $f
  script benchmarks/dqn_her.py --env sb3_hindsight/EmptyRoom-v0 --seeds $(seq 0 9) --n-batches 2200 --eval-freq 22 -f $f
  script benchmarks/dqn_her.py --env sb3_hindsight/BitFlipping16-v0 --seeds $(seq 0 3) --n-batches 15000 --eval-freq 150 -f $f
  script benchmarks/dqn_her.py --env sb3_hindsight/FourRooms-v0 --seeds $(seq 0 4) --n-batches 10000 --eval-freq 100 -f $f
  [ -n "${NO_REPORTS:-}${DRY_RUN:-}" ] || sb3-hindsight report $f
}

# The actor-critics' rules at episode ends, beside the thesis's (its rows are the definitive cells of the same rates):
# -bootstrap bootstraps V where a relabelled episode's data was cut short (the episode ended at the goal it pursued),
# -pursued puts the pursued goals in the actor's goal set; seeds paired with the definitive rows'.
episode_ends() {
  local f=benchmarks/results/episode_ends target env seed runs n algo critic label lr critic_lr rates variant name bootstrap pursued
  for target in BitFlipping8-v0:3:${RUNS_ENDS:-5} FourRooms-v0:0:${RUNS_ENDS_FOUR:-3}; do
    IFS=: read -r env seed runs <<< "$target"
    for rates in hac:mc:HAC_MC:5e-4:1e-5 hac:td:HAC_B:5e-4:1e-5 hahc:mc:HAHC_MC:1e-3:1e-7 hahc:expected_sarsa:HAHC_B:1e-3:1e-6; do
      IFS=: read -r algo critic label lr critic_lr <<< "$rates"
      [ "$env" = BitFlipping8-v0 ] || [ "$algo" = hac ] || lr=5e-4 critic_lr=1e-7  # four rooms' HAHC rates
      for variant in bootstrap:True:False pursued:False:True bootstrap-pursued:True:True; do
        IFS=: read -r name bootstrap pursued <<< "$variant"
        # four rooms (10-20 min a run on a loaded 2-core machine): both changes together, Monte-Carlo critics only
        [ "$env" = BitFlipping8-v0 ] || { [ "$name" = bootstrap-pursued ] && [ "$critic" = mc ]; } || continue
        # HAC_MC's single changes at 10 seeds: bootstrap's gain over the thesis rule is the largest
        case $env:$label-$name in BitFlipping8-v0:HAC_MC-bootstrap | BitFlipping8-v0:HAC_MC-pursued) n=10 ;; *) n=$runs ;; esac
        sweep --algo $algo --env sb3_hindsight/$env --seed $seed --runs $n -f $f/$(slug $env) --label $label-$name \
          --hyperparams critic=$critic learning_rate=$lr critic_learning_rate=$critic_lr bootstrap_cut_short=$bootstrap \
          include_pursued_goals=$pursued
      done
    done
  done
  [ -n "${NO_REPORTS:-}${DRY_RUN:-}" ] || {
    for folder in $f/*/; do sb3-hindsight report "$folder"; done
    python benchmarks/episode_ends.py $f/bitflipping8 $OUT/bitflip8 --env sb3_hindsight/BitFlipping8-v0 --out $f/bitflipping8/paired.md
    python benchmarks/episode_ends.py $f/fourrooms $OUT/fourrooms --env sb3_hindsight/FourRooms-v0 --out $f/fourrooms/paired.md
  }
}

slug() { basename "$1" -v0 | tr '[:upper:]' '[:lower:]'; }

parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=(search_bitflip8 search_actor_critics search_empty_room search_hpgb_policy_rate search_bs16
  search_bs16_baselines search_floor search_bitflip16_floor search_four_rooms search_bs16_four_rooms search_bs16_floor
  bitflip8 actor_critics bitflip8_b5000 bitflip16 empty_room four_rooms bs16 definitive_floor large_envs_reduced dqn_her
  episode_ends)
for part in "${parts[@]}"; do "$part"; done
# NO_REPORTS=1 skips the reports (when parts run one after another).
[ -n "${NO_REPORTS:-}${DRY_RUN:-}" ] || for folder in "$OUT"/*/; do sb3-hindsight report "$folder"; done
