#!/usr/bin/env bash
# An experiment through Slurm against plain `uabs experiment`, on the same machine, in one
# run (not in CI; needs root, slurm-wlm and munge: bash tools/install-deps.sh). Starts a
# private single-node cluster (tools/slurm/local_cluster.sh, one CPU per pair, CPUs = nproc),
# runs the configuration once with `uabs experiment` (all cores) and once with
# tools/slurm/experiment.sh (prepare job, job array, summary job), checks that both give the
# same numbers (tools/slurm/compare_runs.py) and prints the wall times and their ratio.
#   bash bench/slurm_bench.sh                          # the urban preset: ~10 min each on 2 cores
#   PRESET=toy bash bench/slurm_bench.sh               # the toy preset (10 seeds x 6 methods)
#   SEEDS=2 K=10 N=20 bash bench/slurm_bench.sh        # a reduced urban run
# Environment: UABS (binary, default build/uabs), PRESET (toy, urban, urban-bologna),
# SEEDS (seeds 0..S-1), K, N, METHODS (comma list), WORK (folder; default a new temporary one).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
UABS="$(realpath "${UABS:-$ROOT/build/uabs}")"
PRESET="${PRESET:-urban}"
WORK="${WORK:-$(mktemp -d /tmp/uabs-slurm-bench.XXXXXX)}"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
[ -x "$UABS" ] || { echo "slurm_bench: $UABS not built (cmake --build build --target uabs)" >&2; exit 2; }
mkdir -p "$WORK"
WORK="$(realpath "$WORK")"

# shellcheck source=../tools/slurm/local_cluster.sh
source "$ROOT/tools/slurm/local_cluster.sh"
if ! why="$(local_cluster_usable)"; then echo "slurm_bench: $why" >&2; exit 77; fi
trap local_cluster_stop EXIT
trap 'exit 1' INT TERM HUP  # the EXIT trap stops the daemons

# The configuration as a file (experiment.sh takes a preset or a file): the preset plus the
# reductions; a preset's relative scenario path is pinned to this repository.
"$UABS" preset "$PRESET" >"$WORK/preset.json"
/usr/bin/python3 - "$WORK/preset.json" "$WORK/config.json" "$ROOT" "${SEEDS:-}" "${K:-}" "${N:-}" "${METHODS:-}" <<'PY'
import json, os, sys
preset_file, out, root, seeds, k, n, methods = sys.argv[1:]
c = json.load(open(preset_file))
e = c["experiment"]
if seeds: e["seeds"] = list(range(int(seeds)))
if k: e["tasks"] = int(k)
if n: e["episodes"] = int(n)
if methods: e["methods"] = methods.split(",")
sumo = c.get("scenario", {}).get("sumo")
if sumo:
    s = sumo["traffic"]["sumo"]
    for key in ("sumocfg", "net", "osm", "routes"):
        if isinstance(s.get(key), str) and s[key] and not os.path.isabs(s[key]):
            s[key] = os.path.join(root, s[key])
json.dump(c, open(out, "w"), indent=2)
PY
pairs="$("$UABS" experiment "$WORK/config.json" --count-pairs)"
echo "slurm_bench: $PRESET, $pairs pairs, $(nproc) cores; work in $WORK"

t0=$(date +%s.%N)
"$UABS" experiment "$WORK/config.json" --out "$WORK/plain" >"$WORK/plain.out" 2>"$WORK/plain.err"
t1=$(date +%s.%N)
plain=$(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}')
printf 'plain uabs experiment: %.1f s\n' "$plain"

local_cluster_start "$WORK/cluster"
t0=$(date +%s.%N)
UABS_BIN="$UABS" bash "$ROOT/tools/slurm/experiment.sh" "$WORK/config.json" "$WORK/slurm" | tee "$WORK/submit.out"
summary="$(awk '$1 == "summary" && $2 == "job" {print $3}' "$WORK/submit.out")"
state=""
while :; do
  state="$(scontrol show job "$summary" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1 | cut -d= -f2)"
  case "$state" in PENDING|RUNNING|CONFIGURING|COMPLETING|"") sleep 0.5 ;; *) break ;; esac
done
t1=$(date +%s.%N)
slurm=$(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}')
printf 'through Slurm (submit to summary, summary job %s): %.1f s\n' "$state" "$slurm"
[ "$state" = COMPLETED ] || { echo "slurm_bench: the summary job ended $state" >&2; exit 1; }
/usr/bin/python3 "$ROOT/tools/slurm/compare_runs.py" "$WORK/plain" "$WORK/slurm"
printf 'ratio Slurm / plain: %.3f  (%s, %s pairs, %s cores)\n' "$(awk -v a="$slurm" -v b="$plain" 'BEGIN {print a / b}')" "$PRESET" "$pairs" "$(nproc)"
