#!/usr/bin/env bash
# Reproduction of the thesis tables (batch size 2), in resumable parts: every command below is a
# `sb3-hindsight sweep` that skips the runs it already finished, so the script can be stopped and re-run.
# Usage: bash benchmarks/reproduce.sh [PART ...]   (parts: bitflip8 bitflip16 actor_critics grids empty_room_all
#        search_bitflip8 search_actor_critics search_bs16
#        four_rooms_more; default all)
#
# Learning rates come from the searches under benchmarks/results/search/ (a subset of the thesis grid R1/R3;
# see benchmarks/results/RESULTS.md). Seeds: as many as CPU time allowed on a 2-core machine, marked in the
# tables; the thesis used 20 definitive runs per cell.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-benchmarks/results/definitive}
WORKERS=${WORKERS:-1}
TORCH_INIT="policy_kwargs=\"dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='default')\""
sweep() { eval sb3-hindsight sweep --workers "$WORKERS" "$@"; }

bitflip8() {
  local env=sb3_hindsight/BitFlipping8-v0 f=$OUT/bitflip8 runs=${RUNS:-10}
  sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=1e-3
  sweep --algo gcpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=5e-4
  sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams baseline=True learning_rate=1e-3 baseline_learning_rate=1e-5
  sweep --algo gcpg --env $env --runs "$runs" -f $f --hyperparams baseline=True learning_rate=1e-3 baseline_learning_rate=1e-3
  sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams importance_weights=False learning_rate=1e-3 --label HPG-noIS
  # PyTorch's default initialisation instead of the thesis's truncated normal (std 0.01): see RESULTS.md.
  sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=1e-3 "$TORCH_INIT" --label HPG-torchinit
  sweep --algo gcpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=1e-3 "$TORCH_INIT" --label GCPG-torchinit
}

actor_critics() {
  local env=sb3_hindsight/BitFlipping8-v0 f=$OUT/bitflip8 runs=${RUNS_AC:-5}
  sweep --algo hac --env $env --runs "$runs" -f $f --hyperparams critic=mc learning_rate=5e-4 critic_learning_rate=5e-4
  sweep --algo hac --env $env --runs "$runs" -f $f --hyperparams critic=td learning_rate=5e-4 critic_learning_rate=5e-4
  sweep --algo hahc --env $env --runs "$runs" -f $f --hyperparams critic=mc learning_rate=5e-4 critic_learning_rate=1e-7
  sweep --algo hahc --env $env --runs "$runs" -f $f --hyperparams critic=expected_sarsa learning_rate=5e-4 critic_learning_rate=1e-7
}

bitflip16() {
  local env=sb3_hindsight/BitFlipping16-v0 f=$OUT/bitflip16 runs=${RUNS_16:-2}
  sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=1e-3
  sweep --algo gcpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=5e-4
  sweep --algo hahc --env $env --runs "$runs" -f $f --hyperparams critic=mc learning_rate=5e-4 critic_learning_rate=1e-7
}

grids() {
  local runs=${RUNS_GRID:-3}
  for env in sb3_hindsight/EmptyRoom-v0 sb3_hindsight/FourRooms-v0; do
    local f=$OUT/$(basename $env -v0 | tr '[:upper:]' '[:lower:]')
    sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=1e-3
    sweep --algo gcpg --env $env --runs "$runs" -f $f --hyperparams learning_rate=5e-4
    sweep --algo hahc --env $env --runs "$runs" -f $f --hyperparams critic=mc learning_rate=5e-4 critic_learning_rate=1e-7
  done
}

empty_room_all() {
  local env=sb3_hindsight/EmptyRoom-v0 f=$OUT/emptyroom runs=${RUNS_GRID:-3}
  sweep --algo hpg --env $env --runs "$runs" -f $f --hyperparams baseline=True learning_rate=1e-3 baseline_learning_rate=1e-5
  sweep --algo gcpg --env $env --runs "$runs" -f $f --hyperparams baseline=True learning_rate=1e-3 baseline_learning_rate=1e-3
  sweep --algo hac --env $env --runs "$runs" -f $f --hyperparams critic=mc learning_rate=5e-4 critic_learning_rate=5e-4
  sweep --algo hac --env $env --runs "$runs" -f $f --hyperparams critic=td learning_rate=5e-4 critic_learning_rate=5e-4
  sweep --algo hahc --env $env --runs "$runs" -f $f --hyperparams critic=expected_sarsa learning_rate=5e-4 critic_learning_rate=1e-7
}

four_rooms_more() {
  local env=sb3_hindsight/FourRooms-v0 f=$OUT/fourrooms runs=${RUNS_GRID:-3}
  sweep --algo hahc --env $env --runs "$runs" -f $f --hyperparams critic=expected_sarsa learning_rate=5e-4 critic_learning_rate=1e-7
  sweep --algo hac --env $env --runs "$runs" -f $f --hyperparams critic=mc learning_rate=5e-4 critic_learning_rate=5e-4
}


# ---- learning-rate searches (subsets of the thesis grid R1; 3 seeds per setting; see RESULTS.md) ----
search_bitflip8() {
  # At the definitive budget (2000 batches; Table 4.1's search budget is 4000).
  local env=sb3_hindsight/BitFlipping8-v0 f=benchmarks/results/search/bitflip8 runs=${RUNS_SEARCH:-3} budget=""
  sweep --algo hpg --env $env --runs "$runs" -f $f $budget --grid learning_rate=5e-3,1e-3,5e-4
  sweep --algo gcpg --env $env --runs "$runs" -f $f $budget --grid learning_rate=5e-3,1e-3,5e-4,1e-4,5e-5
  sweep --algo hpg --env $env --runs "$runs" -f $f $budget --hyperparams baseline=True learning_rate=1e-3 \
    --grid baseline_learning_rate=1e-3,1e-4,1e-5
  sweep --algo gcpg --env $env --runs "$runs" -f $f $budget --hyperparams baseline=True \
    --grid learning_rate=5e-3,1e-3 baseline_learning_rate=1e-3,1e-4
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
      --grid learning_rate=1e-3,5e-4,1e-4 critic_learning_rate=1e-3,1e-4,1e-5
  done
  for critic in mc expected_sarsa; do
    sweep --algo hahc --env $env --runs "$runs" -f $f --hyperparams critic=$critic \
      --grid learning_rate=1e-3,5e-4 critic_learning_rate=1e-3,1e-5,1e-7
  done
}

slug() { basename "$1" -v0 | tr '[:upper:]' '[:lower:]'; }

parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=(bitflip8 bitflip16 actor_critics grids empty_room_all four_rooms_more)
for part in "${parts[@]}"; do "$part"; done
for folder in "$OUT"/*/; do sb3-hindsight report "$folder"; done
