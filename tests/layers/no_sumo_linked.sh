#!/bin/sh
# no_sumo_linked.sh BINARY...: fails when a binary loads libsumocpp or libtracicpp.
# no_sumo_linked.sh --expect-sumo BINARY: the opposite (proves the check sees SUMO).
expect=0
if [ "$1" = "--expect-sumo" ]; then expect=1; shift; fi
status=0
for bin in "$@"; do
  libs=$(ldd "$bin") || { echo "ldd failed on $bin"; exit 2; }
  if echo "$libs" | grep -Eq 'lib(sumocpp|tracicpp)'; then found=1; else found=0; fi
  if [ "$found" -ne "$expect" ]; then
    echo "$bin: SUMO libraries linked: $found, expected $expect"
    echo "$libs" | grep -E 'sumo|traci'
    status=1
  else
    echo "$bin: SUMO libraries linked: $found (as expected)"
  fi
done
exit $status
