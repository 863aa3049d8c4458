#!/usr/bin/env bash
# A training run whose writes start failing (a full disk, simulated with a
# file size limit: `ulimit -f` with SIGXFSZ ignored, so write() fails with
# EFBIG) must stop with exit 2 and a message naming the file, keep its last
# complete checkpoint, and then resume (or, with none yet, start over) to the
# end with one history. The limits hit config.json, the first checkpoint's
# world model, and a later checkpoint's replay.
#
# Usage: write_failure.sh EGADS_BINARY SOURCE_DIR WORK_DIR
# Exit 0 pass, 1 fail.
set -uo pipefail
egads=$1 src=$2 work=$3
mkdir -p "$work"
steps=200
source "$(dirname "${BASH_SOURCE[0]}")/tiny_run.sh"  # train_args, check_history
failures=0

for limit_kb in 1 300 1000; do
  out="$work/run_$limit_kb"
  rm -rf "$out"
  (trap '' XFSZ; ulimit -f "$limit_kb"; exec "$egads" train "${train_args[@]}" --out "$out") > "$out.log" 2>&1
  rc=$?
  if [[ $rc -ne 2 ]] || ! grep -q "$out/[^ ]*: expected " "$out.log"; then
    echo "FAIL (limit ${limit_kb} KB): exit $rc, expected 2 and a message naming the file"
    cat "$out.log"
    failures=1
    continue
  fi
  if [[ -e "$out/checkpoint" ]]; then
    "$egads" train --out "$out" --resume --quiet > "$out.resume.log" 2>&1
  else
    "$egads" train "${train_args[@]}" --out "$out" > "$out.resume.log" 2>&1  # nothing to resume: start over
  fi
  rc=$?
  if [[ $rc -ne 0 ]]; then
    echo "FAIL (limit ${limit_kb} KB): the run did not continue (exit $rc)"
    cat "$out.resume.log"
    failures=1
    continue
  fi
  check_history "$out" "limit ${limit_kb} KB" || failures=1
done
exit $failures
