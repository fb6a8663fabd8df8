#!/usr/bin/env bash
# A sweep as a Slurm job array on a one-node Slurm on localhost (scripts/slurm-localhost):
# submit 3 shards, wait, collate, and compare byte for byte with the same sweep run locally.
# Exits 77 (ctest SKIP) with the reason when Slurm cannot run here.
# Usage: slurm_sweep_test.sh ENDURE_CLI SOURCE_DIR
set -euo pipefail
cli=$1
src=$2

missing=()
for b in munged slurmctld slurmd sbatch squeue scontrol; do
  command -v "$b" >/dev/null 2>&1 || missing+=("$b")
done
if ((${#missing[@]})); then
  echo "SKIP: Slurm is not installed (missing: ${missing[*]}); install with" \
    "apt-get install --no-install-recommends slurmctld slurmd slurm-client munge"
  exit 77
fi
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  if sudo -n true 2>/dev/null; then
    sudo_cmd=(sudo -n --preserve-env=PATH)
  else
    echo "SKIP: the Slurm daemons need root and sudo asks for a password"
    exit 77
  fi
fi

work=$(mktemp -d)
chmod 0755 "$work"
trap 'rm -rf "$work"' EXIT
cat >"$work/sweep.toml" <<'TOML'
seeds = 3
iterations = 150
[grid]
policy = ["greedy", "energy-aware"]
"comms.comm_range_m" = [0.8, 2.0]
TOML
"$cli" sweep "$work/sweep.toml" --jobs 2 --out "$work/local" >/dev/null

# The job: submit the array, poll squeue until it is gone, check every task COMPLETED.
cat >"$work/job.sh" <<JOB
#!/usr/bin/env bash
set -euo pipefail
id=\$(sbatch --parsable --array=0-2 --output="$work/slurm-%a.out" \\
  --wrap "'$cli' sweep '$work/sweep.toml' --jobs 1 --shard \\\$SLURM_ARRAY_TASK_ID/3 --out '$work/shard'\\\$SLURM_ARRAY_TASK_ID")
id=\${id%%;*}
echo "submitted job array \$id"
for _ in \$(seq 1 600); do
  out=\$(squeue -h -j "\$id" 2>&1) || { echo "squeue failed: \$out" >&2; sleep 0.2; continue; }
  [[ -z \$out ]] && break
  sleep 0.2
done
states=\$(scontrol -o show job "\$id" | grep -o 'JobState=[A-Z]*' | sort | uniq -c)
echo "\$states"
n=\$(scontrol -o show job "\$id" | grep -c 'JobState=COMPLETED')
[[ \$n -eq 3 ]] || { echo "expected 3 COMPLETED tasks, got \$n" >&2; cat "$work"/slurm-*.out >&2 || true; exit 1; }
JOB
chmod +x "$work/job.sh"
"${sudo_cmd[@]}" "$src/scripts/slurm-localhost" run "$work/job.sh"

"$cli" collate "$work/shard0" "$work/shard1" "$work/shard2" --out "$work/merged" >/dev/null
if ! cmp "$work/local/runs.csv" "$work/merged/runs.csv"; then
  echo "FAIL: the Slurm job array's collated runs.csv differs from the local sweep" >&2
  exit 1
fi
echo "PASS: Slurm job array of 3 shards, collated, equals the local sweep"
