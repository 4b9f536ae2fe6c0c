#!/usr/bin/env bash
# The README's two commands (fresh Debian 12, root or sudo; idempotent, fast when nothing changed):
#   bash tools/quickstart.sh run    install what is missing, build, run the main job
#   bash tools/quickstart.sh test   install what is missing, build, run the whole test suite
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${UABS_BUILD_DIR:-$ROOT/build}"
what="${1:-}"
case "$what" in
  run|test) ;;
  *) echo "usage: bash tools/quickstart.sh run|test" >&2; exit 2 ;;
esac

bash "$ROOT/tools/install-deps.sh"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$BUILD" -j "$(nproc)"

case "$what" in
  run)
    shift || true
    exec "$BUILD/uabs" experiment "${UABS_PRESET:-urban}" --out "${UABS_RUN_DIR:-$ROOT/runs/quickstart}" "$@"
    ;;
  test)
    cd "$BUILD"
    exec ctest --output-on-failure -j "$(nproc)" --timeout 900
    ;;
esac
