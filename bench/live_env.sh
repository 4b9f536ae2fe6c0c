# Sourced by bench/dist_bench.sh and bench/fleet_live_bench.sh (with BENCH set to the bench's
# name): ROOT, UABS_BIN ($UABS_BIN, default build/uabs), SUMO_HOME, PY, COMMIT (the git commit,
# marked when src or include differ from it) and the checks that uabs and sumo are there.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
UABS_BIN="${UABS_BIN:-$ROOT/build/uabs}"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
[ -x "$UABS_BIN" ] || { echo "$BENCH: $UABS_BIN is not an executable (build uabs or set UABS_BIN)" >&2; exit 1; }
command -v sumo >/dev/null || { echo "$BENCH: sumo is not installed" >&2; exit 1; }
COMMIT="$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?')"
git -C "$ROOT" diff --quiet HEAD -- src include 2>/dev/null || COMMIT="$COMMIT (+ uncommitted changes)"
