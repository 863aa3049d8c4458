#!/usr/bin/env bash
# Kills a short training run with SIGKILL at every rename of its first two
# checkpoints (each file's .tmp -> name, the slot directory, the link) and at
# several writes of metrics.jsonl, then resumes it (or, when no checkpoint
# was complete yet, reruns the original command) to the end. Every run must
# finish with one consistent history: the final step count, every episode
# number once and in order, env_steps never going back.
#
# Usage: kill_during_checkpoint.sh EGADS_BINARY SOURCE_DIR WORK_DIR
# Exit 0 pass, 1 fail, 77 skip (strace missing or not allowed to trace).
set -uo pipefail
egads=$1 src=$2 work=$3
if ! strace -qq -o /dev/null true 2>/dev/null; then
  echo "skip: strace is missing or may not trace here"
  exit 77
fi
mkdir -p "$work"
steps=150
source "$(dirname "${BASH_SOURCE[0]}")/tiny_run.sh"  # train_args, check_history
failures=0

run_case() {  # $1 = description, rest = strace arguments
  local what=$1
  shift
  local out="$work/run"
  rm -rf "$out"
  # The inner bash reports the kill into killed.log, not into this output.
  bash -c '"$@"' run strace -f -qq -o /dev/null "$@" "$egads" train "${train_args[@]}" --out "$out" \
    > "$work/killed.log" 2>&1
  local killed=$?
  local resume
  "$egads" train --out "$out" --resume --quiet > "$work/resume.log" 2>&1
  resume=$?
  if [[ $resume -eq 2 && ! -e "$out/checkpoint" ]]; then
    # Killed before the first checkpoint was complete: the original command starts over.
    "$egads" train "${train_args[@]}" --out "$out" > "$work/resume.log" 2>&1
    resume=$?
  fi
  if [[ $resume -ne 0 ]]; then
    echo "FAIL ($what; first run exit $killed): resuming exited $resume:"
    tail -3 "$work/resume.log"
    failures=$((failures + 1))
    return
  fi
  check_history "$out" "$what" || failures=$((failures + 1))
}

renames=rename,renameat,renameat2
# Per checkpoint: 6 files, the slot directory, the link (config.json is the 1st rename).
for n in $(seq 1 17); do
  run_case "SIGKILL at rename $n" -e trace=$renames -e inject=$renames:signal=KILL:when=$n
done
for n in 2 5 9; do
  run_case "SIGKILL at metrics write $n" -P "$work/run/metrics.jsonl" -e trace=write -e inject=write:signal=KILL:when=$n
done
if [[ $failures -gt 0 ]]; then
  echo "$failures case(s) failed"
  exit 1
fi
echo "all kill points recovered"
