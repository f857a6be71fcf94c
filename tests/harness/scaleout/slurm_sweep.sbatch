#!/bin/bash
#SBATCH --job-name=fmurun-sweep
#SBATCH --cpus-per-task=1
# One part of a sweep table per Slurm array task:
#   sbatch --array=1-P slurm_sweep.sbatch ROWS_PER_TASK TABLE.csv PARTS_DIR FMURUN [fmurun options] MODEL.fmu
# Task K runs rows (K-1)*ROWS_PER_TASK+1 .. K*ROWS_PER_TASK of TABLE.csv (numbered as in the
# whole table) with `FMURUN --sweep TABLE.csv --rows A-B --jobs $SLURM_CPUS_PER_TASK
# --output-dir PARTS_DIR/rows_A-B`. P must be at least rows/ROWS_PER_TASK (rounded up);
# afterwards sweep_merge.py --table TABLE.csv --output-dir DIR PARTS_DIR/* makes the files
# of one sweep. Paths are those of the node: use a shared file system.
set -eu
if [ $# -lt 5 ]; then
  echo "usage: sbatch --array=1-P $0 ROWS_PER_TASK TABLE.csv PARTS_DIR FMURUN [fmurun options] MODEL.fmu" >&2
  exit 2
fi
per=$1 table=$2 parts=$3 fmurun=$4
shift 4
task=${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=1-P}
case $per in '' | *[!0-9]* | 0*) echo "ROWS_PER_TASK '$per': expected a whole number from 1" >&2; exit 2 ;; esac
case $task in '' | *[!0-9]* | 0*) echo "array task $task: number the tasks from 1 (--array=1-P)" >&2; exit 2 ;; esac
# rows as fmurun counts them: the non-blank lines after the header
n=$(($(grep -c $'[^ \t\r]' "$table" || true) - 1))
if [ "$n" -lt 1 ]; then # no rows (or no table): fmurun says what is wrong
  exec "$fmurun" --sweep "$table" --output-dir "$parts/rows_none" "$@"
fi
count=${SLURM_ARRAY_TASK_COUNT:-0}
if [ $((count * per)) -lt "$n" ]; then
  echo "the array covers rows 1-$((count * per)) of $n: submit with --array=1-$(((n + per - 1) / per))" >&2
  exit 2
fi
first=$(((task - 1) * per + 1))
last=$((task * per < n ? task * per : n))
if [ "$first" -gt "$n" ]; then
  echo "task $task: no rows left (the table has $n)"
  exit 0
fi
exec "$fmurun" --sweep "$table" --rows "$first-$last" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --output-dir "$parts/rows_$first-$last" "$@"
