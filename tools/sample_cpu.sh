#!/bin/bash
# Samples, every 5 s until stopped, the cumulative CPU seconds (user + system, own and
# waited-for children, from /proc/PID/stat) and the wall seconds of every running
# `BINARY experiment ... --out DIR` process, writing the last sample to DIR/process_cpu.txt
# as "cpu_s=... wall_s=...". A run's final value is short by at most one interval.
#   tools/sample_cpu.sh [BINARY]      (default: runs/bin/uabs, the copy the runs used)
# Run it from the source tree next to the runs, e.g. `setsid tools/sample_cpu.sh &`.
bin=${1:-runs/bin/uabs}
tck=$(getconf CLK_TCK)
while true; do
  for p in $(pgrep -f "^$bin experiment"); do
    out=$(tr '\0' '\n' < /proc/$p/cmdline 2>/dev/null | grep -A1 -- '^--out$' | tail -1)
    read -r ut st cut cst start < <(awk '{print $14, $15, $16, $17, $22}' /proc/$p/stat 2>/dev/null) || continue
    [ -z "$ut" ] || [ ! -d "$out" ] && continue
    up=$(awk '{print $1}' /proc/uptime)
    echo "cpu_s=$(( (ut + st + cut + cst) / tck )) wall_s=$(awk -v u=$up -v s=$start -v t=$tck 'BEGIN{printf "%d", u - s / t}')" \
      > "$out/process_cpu.txt"
  done
  sleep 5
done
