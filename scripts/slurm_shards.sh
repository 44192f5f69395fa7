#!/usr/bin/env bash
# Slurm array job: augment a folder of recordings on N nodes with `augscope batch --shard I/N`,
# then merge the shard outputs into one batch folder equal to a single-machine run.
#
#   sbatch --array=1-8 scripts/slurm_shards.sh assets/examples out/batch      # 8 shards
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "build/augscope merge out/batch.shards/* --out out/batch"            # after all of them
#
# KIND=render or KIND=evaluate shards `augscope render BATCH_DIR` (a gallery) or `augscope evaluate
# RUN_DIR` the same way instead (INPUT is then the batch folder of runs; merge the same way):
#   KIND=evaluate sbatch --array=1-4 scripts/slurm_shards.sh out/batch out/eval --include-rejected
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
augscope=${AUGSCOPE:-build/augscope}
count=${SLURM_ARRAY_TASK_COUNT:?run me with sbatch --array=1-N}
index=${SLURM_ARRAY_TASK_ID:?run me with sbatch --array=1-N}
# Array ids must run 1..N (sbatch --array=1-N) so that shard I of N is task I.
case "${KIND:-batch}" in
  batch)
    "$augscope" batch "$examples" --shard "$index/$count" -j "${SLURM_CPUS_PER_TASK:-0}" \
      --seed "${SEED:-0}" "$@" --out "$out.shards/$index" ;;
  render) "$augscope" render "$examples" --shard "$index/$count" "$@" --out "$out.shards/$index" ;;
  evaluate)
    "$augscope" evaluate "$examples" --shard "$index/$count" -j "${SLURM_CPUS_PER_TASK:-0}" \
      --seed "${SEED:-0}" "$@" --out "$out.shards/$index" ;;
  *) echo "slurm_shards.sh: KIND is '$KIND', expected batch, render or evaluate" >&2; exit 2 ;;
esac
