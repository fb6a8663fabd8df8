#!/usr/bin/env bash
# Sharding without Slurm (GNU parallel style): three `endure sweep --shard K/3` processes run at
# once in the background, `endure collate` merges them, and the result must equal the same sweep
# run unsharded, byte for byte. Usage: shards_parallel_test.sh ENDURE_CLI SOURCE_DIR
set -euo pipefail
cli=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cat >"$work/sweep.toml" <<'TOML'
seeds = 3
iterations = 150
[grid]
policy = ["greedy", "energy-aware"]
"comms.comm_range_m" = [0.8, 2.0]
TOML

"$cli" sweep "$work/sweep.toml" --jobs 2 --out "$work/all" >/dev/null
pids=()
for k in 0 1 2; do
  "$cli" sweep "$work/sweep.toml" --jobs 1 --shard "$k/3" --out "$work/shard$k" >/dev/null &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
"$cli" collate "$work/shard0" "$work/shard1" "$work/shard2" --out "$work/merged" >/dev/null

if ! cmp "$work/all/runs.csv" "$work/merged/runs.csv"; then
  echo "FAIL: collated shards differ from the unsharded sweep" >&2
  diff "$work/all/runs.csv" "$work/merged/runs.csv" | head -20 >&2
  exit 1
fi
rows=$(($(wc -l <"$work/merged/runs.csv") - 1))
[[ $rows -eq 12 ]] || { echo "FAIL: expected 12 runs, found $rows" >&2; exit 1; }
echo "PASS: 3 parallel shards collated equal the unsharded sweep ($rows runs)"
