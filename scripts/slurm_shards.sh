#!/usr/bin/env bash
# Slurm array job: augment a folder of recordings on N nodes with `augscope batch --shard I/N`,
# then merge the shard outputs into one batch folder equal to a single-machine run.
#
#   sbatch --array=1-8 scripts/slurm_shards.sh assets/examples out/batch      # 8 shards
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "build/app/augscope merge out/batch.shards/* --out out/batch"            # after all of them
#
# Every task runs the same command line (same seed and options), so the shards belong together;
# `augscope merge` checks that (shard.json) and refuses shards of different runs.
#SBATCH --job-name=augscope-shard
#SBATCH --cpus-per-task=8
#SBATCH --time=02:00:00
#SBATCH --output=augscope-shard-%A_%a.log
set -euo pipefail
examples=${1:?usage: slurm_shards.sh EXAMPLES_DIR OUT_DIR [augment options...]}
out=${2:?usage: slurm_shards.sh EXAMPLES_DIR OUT_DIR [augment options...]}
shift 2
augscope=${AUGSCOPE:-build/app/augscope}
count=${SLURM_ARRAY_TASK_COUNT:?run me with sbatch --array=1-N}
index=${SLURM_ARRAY_TASK_ID:?run me with sbatch --array=1-N}
# Array ids must run 1..N (sbatch --array=1-N) so that shard I of N is task I.
"$augscope" batch "$examples" --shard "$index/$count" -j "${SLURM_CPUS_PER_TASK:-0}" \
  --seed "${SEED:-0}" "$@" --out "$out.shards/$index"
