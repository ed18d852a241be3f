#!/usr/bin/env bash
# `gridfuse evaluate --executor slurm` on a real one-node Slurm cluster (scripts/slurm-local.sh):
# the adpwa design (2 repetitions) through a job array equals the local run file for file; after a
# few results are removed, --resume resubmits exactly those sessions; the merged results.sqlite
# holds every score and combines with another design's. Skipped (exit 77) without Slurm or root.
# Usage: slurm_test.sh GRIDFUSE SOURCE_DIR WORK_DIR
set -euo pipefail
gf=$1 src=$2 work=$3
if ! command -v slurmctld > /dev/null || [ "$(id -u)" -ne 0 ]; then
  echo "slurm_test: skipped (needs root and Debian's slurm-wlm and munge)"; exit 77
fi
rm -rf "$work" && mkdir -p "$work"
cluster="$work/cluster"
trap '"$src/scripts/slurm-local.sh" stop "$cluster" > /dev/null' EXIT
"$src/scripts/slurm-local.sh" start "$cluster"
export SLURM_CONF="$cluster/slurm.conf"
design="$src/configs/experiments/adpwa.yaml"
fail() { echo "slurm_test: $*"; exit 1; }

"$gf" evaluate "$design" --repetitions 2 --out "$work/local" > /dev/null
"$gf" evaluate "$design" --repetitions 2 --plan | tail -1 | grep -q "^8 sessions" || fail "--plan"
"$gf" evaluate "$design" --repetitions 2 --out "$work/slurm" --executor slurm \
  --sessions-per-task 3 --slurm-args "--time=00:10:00 --job-name='gridfuse test'" > "$work/first.log"
grep -q "submitting 8 of 8 sessions as 3 array tasks" "$work/first.log" || { cat "$work/first.log"; fail "first submission"; }
for f in measures.csv stats.json report.md; do
  cmp "$work/local/$f" "$work/slurm/$f" || fail "$f differs from the local run"
done
[ "$(sqlite3 "$work/slurm/results.sqlite" 'SELECT COUNT(*) FROM results_flat')" = 160 ] ||
  fail "results.sqlite: expected 8 sessions x 5 algorithms x 4 measures"
cmp <(sqlite3 "$work/slurm/results.sqlite" 'SELECT value FROM results_flat ORDER BY design, experiment, repetition, algorithm, measure') \
    <(sqlite3 "$work/local/results.sqlite" 'SELECT value FROM results_flat ORDER BY design, experiment, repetition, algorithm, measure') ||
  fail "results.sqlite differs from the local run's"

# A node failure: three sessions lose their results; --resume submits exactly those.
rm "$work/slurm/slurm/results/"{1,4,6}.outcome
if "$gf" evaluate "$design" --repetitions 3 --out "$work/slurm" --executor slurm --resume > "$work/wrong.log" 2>&1; then
  fail "a resume with other settings was accepted"
fi
grep -q "planned with other settings" "$work/wrong.log" || { cat "$work/wrong.log"; fail "wrong-settings message"; }
"$gf" evaluate "$design" --repetitions 2 --out "$work/slurm" --executor slurm --resume > "$work/resume.log"
grep -q "3 of 8 sessions have no results yet" "$work/resume.log" || { cat "$work/resume.log"; fail "resume count"; }
grep -q "submitting 3 of 8 sessions" "$work/resume.log" || fail "resume submission"
python3 -c "import json,sys; s=json.load(open(sys.argv[1]))['sessions']; sys.exit(s != [1, 4, 6])" \
  "$work/slurm/slurm/submissions/1.json" || fail "the resubmission is not sessions 1, 4, 6"
for f in measures.csv stats.json report.md; do
  cmp "$work/local/$f" "$work/slurm/$f" || fail "$f differs after the resume"
done

# A session whose results never arrive is named by the merge (an sbatch that accepts the array
# but runs nothing), and the evaluation stays resumable.
rm "$work/slurm/slurm/results/5.outcome"
mkdir -p "$work/fake" && printf '#!/bin/sh\necho 4242\n' > "$work/fake/sbatch" && chmod +x "$work/fake/sbatch"
if PATH="$work/fake:$PATH" "$gf" evaluate "$design" --repetitions 2 --out "$work/slurm" --executor slurm --resume > "$work/lost.log" 2>&1; then
  fail "a merge with a missing session succeeded"
fi
grep -q "1 of 8 sessions have no results" "$work/lost.log" && grep -q "session 5 (experiment 3, repetition 1)" "$work/lost.log" ||
  { cat "$work/lost.log"; fail "the missing session is not named"; }
cmp "$work/local/stats.json" "$work/slurm/stats.json" || fail "the failed merge changed the outputs"

# --no-wait returns after submitting; a later --resume merges once the array is done.
"$gf" evaluate "$design" --repetitions 2 --out "$work/slurm" --executor slurm --resume --no-wait > "$work/nowait.log"
job=$(sed -n 's/^job \([0-9]*\) submitted$/\1/p' "$work/nowait.log")
[ -n "$job" ] || { cat "$work/nowait.log"; fail "no job id after --no-wait"; }
for _ in $(seq 600); do [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break; sleep 0.2; done
"$gf" evaluate "$design" --repetitions 2 --out "$work/slurm" --executor slurm --resume > "$work/merge.log"
grep -q "0 of 8 sessions have no results yet" "$work/merge.log" || { cat "$work/merge.log"; fail "merge after --no-wait"; }
cmp "$work/local/stats.json" "$work/slurm/stats.json" || fail "stats.json differs after --no-wait"
"$gf" evaluate-task "$work/slurm" 99 0 > /dev/null 2>&1 && fail "a task of a submission that does not exist ran"

# Databases of several designs combine.
"$gf" evaluate "$src/configs/experiments/extended_framework.yaml" --repetitions 2 --out "$work/ext" > /dev/null
"$gf" evaluate merge "$work/local" "$work/ext" -o "$work/all.sqlite" | grep -q "2 designs from 2 databases" || fail "merge"
[ "$(sqlite3 "$work/all.sqlite" 'SELECT COUNT(DISTINCT design) FROM results_flat')" = 2 ] || fail "merged designs"
echo "slurm_test: ok"
