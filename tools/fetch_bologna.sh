#!/usr/bin/env bash
# Downloads the Bologna scenarios (acosta, pasubio, joined) from the public SUMO scenario
# collection (https://github.com/DLR-TS/sumo-scenarios, Eclipse Public License 2.0) for
# users who have the internet. Nothing in the build or the tests needs it: tests that use
# Bologna look in ../shared/scenarios/bologna or in $UABS_BOLOGNA_DIR and skip otherwise.
#
#   bash tools/fetch_bologna.sh [DEST]        DEST defaults to ~/.cache/uabs/scenarios/bologna
#   UABS_SCENARIOS_REF=<branch|tag|commit>    which revision to fetch (default: main)
#
# Afterwards: export UABS_BOLOGNA_DIR=DEST (tests, bench) or point sumo.sumocfg at
# DEST/joined/run.sumocfg. The files are data, not part of uabs: do not commit them.
set -euo pipefail
DEST="${1:-${XDG_CACHE_HOME:-$HOME/.cache}/uabs/scenarios/bologna}"
REF="${UABS_SCENARIOS_REF:-main}"
BASE="https://raw.githubusercontent.com/DLR-TS/sumo-scenarios/$REF/bologna"

declare -A FILES=(
  [acosta]="run.sumocfg acosta_buslanes.net.xml acosta.rou.xml acosta_busses.rou.xml acosta_bus_stops.add.xml acosta_detectors.add.xml acosta_tls.add.xml acosta_vtypes.add.xml settings.gui.xml"
  [pasubio]="run.sumocfg pasubio_buslanes.net.xml pasubio.rou.xml pasubio_busses.rou.xml pasubio_bus_stops.add.xml pasubio_detectors.add.xml pasubio_tls.add.xml pasubio_vtypes.add.xml"
  [joined]="run.sumocfg joined_buslanes.net.xml joined.rou.xml joined_busses.rou.xml joined_bus_stops.add.xml joined_detectors.add.xml joined_tls.add.xml joined_vtypes.add.xml"
)

if command -v curl >/dev/null 2>&1; then
  fetch() { curl --fail --silent --show-error --location --retry 3 --connect-timeout 15 -o "$2" "$1"; }
elif command -v wget >/dev/null 2>&1; then
  fetch() { wget --quiet --tries=3 --timeout=15 -O "$2" "$1"; }
else
  echo "fetch_bologna: neither curl nor wget is installed" >&2; exit 1
fi

TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
for scenario in acosta pasubio joined; do
  mkdir -p "$TMP/$scenario"
  for f in ${FILES[$scenario]}; do
    if ! fetch "$BASE/$scenario/$f" "$TMP/$scenario/$f"; then
      echo "fetch_bologna: cannot download $BASE/$scenario/$f (no internet, or the file moved upstream; try UABS_SCENARIOS_REF=<commit>)" >&2
      exit 1
    fi
  done
  grep -q "<sumoConfiguration" "$TMP/$scenario/run.sumocfg" || { echo "fetch_bologna: $scenario/run.sumocfg is not a SUMO configuration" >&2; exit 1; }
done
fetch "https://raw.githubusercontent.com/DLR-TS/sumo-scenarios/$REF/LICENSE" "$TMP/LICENSE" || true

# Only now touch DEST, so an interrupted download leaves no half scenario behind.
mkdir -p "$DEST"
for scenario in acosta pasubio joined; do
  rm -rf "${DEST:?}/$scenario"
  mv "$TMP/$scenario" "$DEST/$scenario"
done
[ -f "$TMP/LICENSE" ] && mv "$TMP/LICENSE" "$DEST/LICENSE"
echo "fetch_bologna: Bologna scenarios (ref $REF) in $DEST"
du -sh "$DEST"/* | sed 's/^/  /'
echo "fetch_bologna: for tests and the bench: export UABS_BOLOGNA_DIR=$DEST"
