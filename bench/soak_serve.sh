#!/usr/bin/env bash
# Soak run of `uabs serve` (not in CI): TASKS small tasks dropped into the spool, served
# one after the other; resident memory (VmRSS) sampled five times a second and reported after
# the first task and at the end (it must stay flat), and tasks per minute.
#   bash bench/soak_serve.sh                 # 200 tasks, N = 10, T = 60, 50 meta-iterations
#   TASKS=500 N=10 bash bench/soak_serve.sh
#   KIND=sumo bash bench/soak_serve.sh       # SUMO tasks on the default scenario (embedded libsumo)
# Environment: UABS (binary, default build/uabs), TASKS, N, T, META (CoMPS meta-iterations),
# WORK (folder; default a new temporary one), RSS_SLACK_KB (allowed growth, default 8192).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
UABS="${UABS:-$ROOT/build/uabs}"
TASKS="${TASKS:-200}"
N="${N:-10}"
T="${T:-60}"
META="${META:-50}"
RSS_SLACK_KB="${RSS_SLACK_KB:-8192}"
KIND="${KIND:-toy}"
WORK="${WORK:-$(mktemp -d /tmp/uabs-soak.XXXXXX)}"
state="$WORK/state"; spool="$WORK/spool"
mkdir -p "$spool"
[ -x "$UABS" ] || { echo "soak: $UABS not built (cmake --build build --target uabs)" >&2; exit 2; }

# Task files: alternately a toy task (either direction) and a scripted task with 1..6
# vehicles; KIND=sumo: synthetic tasks of 3..8 ground users on the default SUMO scenario.
for ((i = 0; i < TASKS; i++)); do
  name=$(printf 'soak-%04d.json' "$i")
  if [ "$KIND" = sumo ]; then
    printf '{"kind":"sumo","id":"sumo-%d","scenario":"%s","seed":%d,"demand":{"g_min":3,"g_max":8,"depart_max_step":10}}\n' \
      "$i" "$ROOT/sumo_scenarios/default/default.sumocfg" "$i" > "$spool/.$name.part"
  elif (( i % 2 == 0 )); then
    cw=$([ $(( (i / 2) % 2 )) -eq 0 ] && echo true || echo false)
    printf '{"kind":"toy","id":"toy-%d","clockwise":%s}\n' "$i" "$cw" > "$spool/.$name.part"
  else
    g=$(( 1 + i % 6 )); vehicles=""
    for ((k = 0; k < g; k++)); do
      x=$(( -20 + 6 * k ))
      vehicles+="${vehicles:+,}{\"path\":[[$x,0],[$x,40],[20,40]],\"speed_mps\":1,\"start_step\":$(( 1 + k ))}"
    done
    printf '{"kind":"scripted","id":"scripted-%d","vehicles":[%s]}\n' "$i" "$vehicles" > "$spool/.$name.part"
  fi
  mv "$spool/.$name.part" "$spool/$name"
done

start=$(date +%s.%N)
"$UABS" serve --state "$state" --spool "$spool" -N "$N" --set "task.horizon_steps=$T" \
  --set "comps.meta_iterations=$META" --settle 0 --poll 0.05 --exit-when-idle 2> "$WORK/serve.log" &
pid=$!
rss() { awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true; }
done_tasks() { grep -c '"event":"done"' "$state/journal.jsonl" 2>/dev/null || true; }
rss_first=""; rss_last=""; rss_max=0
: > "$WORK/rss.tsv"
while kill -0 "$pid" 2>/dev/null; do
  r=$(rss); d=$(done_tasks)
  if [ -n "$r" ]; then
    printf '%s\t%s\t%s\n' "$(date +%s)" "${d:-0}" "$r" >> "$WORK/rss.tsv"
    [ -z "$rss_first" ] && [ "${d:-0}" -ge 1 ] && rss_first=$r
    rss_last=$r; (( r > rss_max )) && rss_max=$r
    printf '\rsoak: %s/%s tasks, RSS %s kB' "${d:-0}" "$TASKS" "$r" >&2
  fi
  sleep 0.2
done
code=0
wait "$pid" || code=$?
end=$(date +%s.%N)
echo >&2
d=$(done_tasks)
secs=$(echo "$end - $start" | bc -l)
rate=$(echo "$d * 60 / $secs" | bc -l)
echo "soak: exit $code, $d of $TASKS $KIND tasks done in $(printf '%.1f' "$secs") s: $(printf '%.1f' "$rate") tasks/min (N=$N, T=$T, I_meta=$META)"
echo "soak: RSS after the first task ${rss_first:-?} kB, at the end ${rss_last:-?} kB, max $rss_max kB (samples: $WORK/rss.tsv)"
"$UABS" inspect "$state" | sed -n '1,4p'
if [ -n "$rss_first" ] && [ -n "$rss_last" ] && (( rss_last > rss_first + RSS_SLACK_KB )); then
  echo "soak: FAIL: resident memory grew by $(( rss_last - rss_first )) kB (> $RSS_SLACK_KB kB)"; exit 1
fi
[ "$d" -eq "$TASKS" ] || { echo "soak: FAIL: $d of $TASKS tasks done"; exit 1; }
echo "soak: PASS (memory flat within $RSS_SLACK_KB kB; state in $WORK)"
