#!/bin/bash
# The definitive runs of benchmarks/results/random_starts/ (seeds 0-9, 0-4 for 16 bits; the searches used 11-15), one
# process at a time. Without an argument, everything; with "part1" to "part4", the runs of each step.
set -euo pipefail
cd "$(dirname "$0")/../../.."
S=benchmarks/studies/random_starts/sb3_bit_flipping.py
D=benchmarks/results/random_starts
mkdir -p $D
RELU="activation_fn=nn.ReLU, weight_init='default', relative_goal=True"
REC_RAW="dict(batch_size=4, pursued_goal_weight=1.0, policy_kwargs=dict($RELU))"
REC="dict(batch_size=4, pursued_goal_weight=1.0, policy_kwargs=dict($RELU, raw_goal=False))"
REC_3E4="dict(batch_size=4, learning_rate=3e-4, pursued_goal_weight=1.0, policy_kwargs=dict($RELU, raw_goal=False))"
# HPG's defaults since they learn these tasks (the thesis's settings were the defaults before: "dict()" above)
DEFAULTS="dict(batch_size=4, learning_rate=3e-4, pursued_goal_weight=1.0, gamma=0.9, policy_kwargs=dict($RELU, raw_goal=False))"
RAND=(--env sb3_hindsight/BitFlipping-v0 --env-kwargs "dict(start='uniform')")
run8() { OMP_NUM_THREADS=1 python $S --seeds 0 1 2 3 4 5 6 7 8 9 --eval-at 5000 10000 20000 "$@"; }  # ~25 s a seed
run16() { OMP_NUM_THREADS=1 python $S --seeds 0 1 2 3 4 --n-bits 16 --eval-at 25000 50000 100000 "$@"; }  # ~2.5 min
PART=${1:-all}
if [ "$PART" = all ] || [ "$PART" = part1 ]; then
  run8 --algo hpg --hyperparams "$REC_RAW" --out $D/sb3_8.jsonl
  run8 --algo hpg --hyperparams "$REC_RAW" "${RAND[@]}" --out $D/random_goal_8.jsonl
  run8 --algo hpg --hyperparams "dict()" --out $D/sb3_8.jsonl
  run8 --algo hpg --hyperparams "dict()" "${RAND[@]}" --out $D/random_goal_8.jsonl
  OMP_NUM_THREADS=1 python $S --algo dqn_her --seeds 0 1 2 3 4 --eval-at 5000 10000 20000 --out $D/sb3_8.jsonl  # ~6 min
fi
if [ "$PART" = all ] || [ "$PART" = part2 ]; then
  run8 --algo hpg --hyperparams "$REC" --out $D/sb3_8.jsonl
  run8 --algo hpg --hyperparams "$REC" "${RAND[@]}" --out $D/random_goal_8.jsonl
  run16 --algo hpg --hyperparams "$REC" --out $D/sb3_16.jsonl
  run16 --algo hpg --hyperparams "$REC" "${RAND[@]}" --out $D/random_goal_16.jsonl
  OMP_NUM_THREADS=1 python $S --algo dqn_her --seeds 0 --n-bits 16 --eval-at 25000 50000 100000 --out $D/sb3_16.jsonl
fi
if [ "$PART" = all ] || [ "$PART" = part3 ]; then
  run8 --algo hpg --hyperparams "$REC_3E4" --out $D/sb3_8.jsonl
  run8 --algo hpg --hyperparams "$REC_3E4" "${RAND[@]}" --out $D/random_goal_8.jsonl
  run16 --algo hpg --hyperparams "$REC_3E4" --out $D/sb3_16.jsonl
  run16 --algo hpg --hyperparams "$REC_3E4" "${RAND[@]}" --out $D/random_goal_16.jsonl
  OMP_NUM_THREADS=1 python $S --algo dqn_her --seeds 1 2 --n-bits 16 --eval-at 25000 50000 100000 --out $D/sb3_16.jsonl
fi
if [ "$PART" = all ] || [ "$PART" = part4 ]; then
  run8 --algo hpg --hyperparams "$DEFAULTS" --out $D/sb3_8.jsonl
  run8 --algo hpg --hyperparams "$DEFAULTS" "${RAND[@]}" --out $D/random_goal_8.jsonl
  run16 --algo hpg --hyperparams "$DEFAULTS" --out $D/sb3_16.jsonl
  run16 --algo hpg --hyperparams "$DEFAULTS" "${RAND[@]}" --out $D/random_goal_16.jsonl
  OMP_NUM_THREADS=1 python $S --algo dqn_her --seeds 0 1 2 3 4 --eval-at 5000 10000 20000 "${RAND[@]}" --out $D/random_goal_8.jsonl
fi
