#!/usr/bin/env bash
# Runs one world-model training step benchmark in egads and in PyTorch with
# the same shapes and thread count, and prints ours / PyTorch.
#
#   tools/bench/compare_train_step.sh [--image-size 64|128] [--threads N] [--rounds R] [--repeats K]
#
# --repeats K sets the timed steps per run (after one warm-up) on both sides.
# Ours runs as `build/egads bench train-step --image-size N --threads T --json`
# (override with EGADS_BENCH_CMD, e.g. EGADS_BENCH_CMD="/path/to/driver train").
# The two runs alternate R times (default 1) so that a change in machine load
# hits both; each prints one JSON line, and the summary uses the medians.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
image_size=64
threads=2
rounds=1
repeats=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --image-size) image_size="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --repeats) repeats=(--repeats "$2"); shift 2 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
done
ours_cmd="${EGADS_BENCH_CMD:-$root/build/egads bench train-step}"
python="${PYTHON:-/usr/bin/python3}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
for ((r = 0; r < rounds; ++r)); do
  # The JSON may be pretty-printed over several lines: keep one compact line.
  $ours_cmd --image-size "$image_size" --threads "$threads" "${repeats[@]}" --json |
    "$python" -c 'import json, sys; s = sys.stdin.read(); print(json.dumps(json.loads(s[s.index("{"):])))' \
      >> "$out/ours.jsonl"
  "$python" "$here/train_step_torch.py" --image-size "$image_size" --threads "$threads" "${repeats[@]}" --json >> "$out/torch.jsonl"
done
"$python" - "$out/ours.jsonl" "$out/torch.jsonl" <<'PY'
import json, statistics, sys
ours = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
torch = [json.loads(l) for l in open(sys.argv[2]) if l.strip()]
def med(rows, key):
    return statistics.median(r[key] for r in rows)
o_ms, t_ms = med(ours, "ms_per_step"), med(torch, "ms_per_step")
print(f"image {ours[0]['image_size']} px, {ours[0]['threads']} threads, batch {ours[0]['batch']} x seq {ours[0]['seq']}")
print(f"  egads   : {o_ms:10.1f} ms/step  {med(ours, 'gflops'):6.1f} GFLOP/s  ({ours[0]['gflop_per_step']:.1f} GFLOP/step)")
print(f"  pytorch : {t_ms:10.1f} ms/step  {med(torch, 'gflops'):6.1f} GFLOP/s  ({torch[0]['gflop_per_step']:.1f} GFLOP/step)")
for name in ours[0]["parts_ms"]:
    print(f"    {name:20s} egads {statistics.median(r['parts_ms'][name] for r in ours):9.1f} ms"
          f"   pytorch {statistics.median(r['parts_ms'][name] for r in torch):9.1f} ms")
print(f"  ratio ours / pytorch = {o_ms / t_ms:.3f}")
print(f"  egads step / its GEMMs alone = {med(ours, 'step_over_gemm_only'):.2f}"
      f" (GEMMs alone {med(ours, 'gemm_only_ms'):.1f} ms, {med(ours, 'gemm_only_gflops'):.1f} GFLOP/s)")
print(json.dumps({"image_size": ours[0]["image_size"], "threads": ours[0]["threads"], "ours_ms": o_ms,
                  "torch_ms": t_ms, "ratio": o_ms / t_ms, "ours_gflops": med(ours, "gflops"),
                  "torch_gflops": med(torch, "gflops")}))
PY
