#!/bin/bash
# HPPO's runs of benchmarks/results/hppo/ (search seed 100 in search/; definitive seeds from 0), one process per
# core. Without an argument, everything; with "search", "thesis" or "sb3" one part.
#   search: the four rooms ablation (seed 100) and bit flipping 8 settings, zoo_configs/hppo.yml plus one change each
#   thesis: the thesis's four tasks at the thesis's budgets in episodes (zoo_configs/hppo.yml), seeds 0-9 (also part
#           hppo_thesis of benchmarks/cells.yml, which has trained the later seeds)
#   sb3:    SB3's BitFlippingEnv(n_bits=8), greedy successes of 100 at 5k / 10k / 20k steps, the class defaults;
#           then the speed comparison with SB3's PPO
set -euo pipefail
cd "$(dirname "$0")/../../.."
R=benchmarks/results/hppo
SEEDS=${SEEDS:-"0 1 2 3 4 5 6 7 8 9"}
SEEDS_FOUR=${SEEDS_FOUR:-"0 1 2 3"}
SEEDS_16=${SEEDS_16:-"0 1"}
train() {  # label, env, seed, extra arguments
  local label=$1 env=$2 seed=$3
  shift 3
  OMP_NUM_THREADS=1 sb3-hindsight train --algo hppo --env "$env" --seed "$seed" --label "$label" "$@"
}
PART=${1:-all}
if [ "$PART" = all ] || [ "$PART" = search ]; then
  F=(-f $R/search)
  E=sb3_hindsight/FourRooms-v0
  train "HPPO K16" $E 100 "${F[@]}" &
  train "HPPO ent01" $E 100 "${F[@]}" --hyperparams ent_coef=0.01
  wait
  train "HPPO rare" $E 100 "${F[@]}" --hyperparams goal_selection="'rare'" &
  train "HPPO rare_ent01" $E 100 "${F[@]}" --hyperparams goal_selection="'rare'" ent_coef=0.01
  wait
  train "HPPO replay8" $E 100 "${F[@]}" --hyperparams value_replay=8 &
  train "HPPO replay8_ent01" $E 100 "${F[@]}" --hyperparams value_replay=8 ent_coef=0.01
  wait
  train "HPPO noIS" $E 100 "${F[@]}" --hyperparams importance_weights=False &
  train "HPPO noIS_ent01" $E 100 "${F[@]}" --hyperparams importance_weights=False ent_coef=0.01
  wait
  train "HPPO gamma1" $E 100 "${F[@]}" --hyperparams gamma=1.0 &
  train "HPPO gamma097" $E 100 "${F[@]}" --hyperparams gamma=0.97
  wait
  # a behaviour policy other than the policy (epsilon-uniform), and more bootstrapping in the advantages and targets
  train "HPPO eps01" $E 100 "${F[@]}" --hyperparams exploration_epsilon=0.1 &
  train "HPPO eps03" $E 100 "${F[@]}" --hyperparams exploration_epsilon=0.3
  wait
  train "HPPO lambda05" $E 100 "${F[@]}" --hyperparams gae_lambda=0.5 &
  train "HPPO lambda00" $E 100 "${F[@]}" --hyperparams gae_lambda=0.0
  wait
  # where the weights of the far goals go, in one batch of 400 episodes of three of these final policies
  OMP_NUM_THREADS=1 python benchmarks/studies/hppo/far_goal_weights.py $R/search/hppo/*FourRooms*_80d66d878800/model.zip \
    $R/search/hppo/*FourRooms*_c6f546cac548/model.zip $R/search/hppo/*FourRooms*_80c16a762e12/model.zip --episodes 400 \
    --out $R/far_goal_weights.json
  train "HPPO K16" sb3_hindsight/BitFlipping8-v0 100 "${F[@]}" &
  train "HPPO B4" sb3_hindsight/BitFlipping8-v0 100 "${F[@]}" --batch-size 4 --n-batches 1000 --eval-freq 10
  wait
fi
if [ "$PART" = all ] || [ "$PART" = thesis ]; then
  # four rooms (~10 min a run) and bit flipping 16 (~10 min) have fewer seeds so far: SEEDS_FOUR / SEEDS_16="0 ... 9"
  for env in BitFlipping8 EmptyRoom FourRooms BitFlipping16; do
    seeds=$SEEDS
    case $env in FourRooms) seeds=$SEEDS_FOUR ;; BitFlipping16) seeds=$SEEDS_16 ;; esac
    for seed in $seeds; do
      train "HPPO" sb3_hindsight/$env-v0 "$seed" -f $R/thesis &
      [ $((seed % 2)) = 1 ] && wait
    done
    wait
  done
fi
if [ "$PART" = all ] || [ "$PART" = sb3 ]; then
  OMP_NUM_THREADS=1 python benchmarks/studies/random_starts/sb3_bit_flipping.py --algo hppo --seeds 0 1 2 3 4 \
    --eval-at 5000 10000 20000 --out $R/sb3_8.jsonl
  # two single changes, searched on seeds 100-104 after the defaults' definitive runs, then on the definitive seeds
  for change in "dict(target_kl=0.02)" "dict(learning_rate=1e-4)"; do
    for target in "100 101 102 103 104:$R/search/sb3_8.jsonl" "0 1 2 3 4:$R/sb3_8.jsonl"; do
      OMP_NUM_THREADS=1 python benchmarks/studies/random_starts/sb3_bit_flipping.py --algo hppo --seeds ${target%%:*} \
        --eval-at 5000 10000 20000 --hyperparams "$change" --out ${target##*:}
    done
  done
  OMP_NUM_THREADS=1 python benchmarks/studies/hppo/speed.py --out $R/speed.json
fi
