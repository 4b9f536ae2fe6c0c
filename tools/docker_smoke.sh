#!/usr/bin/env bash
# Builds the uabs image for real and runs it (docs/docker.md):
#   1. engine   a Docker engine: $DOCKER_HOST if set (used as is, never stopped), else our own
#               dockerd (root; Debian's docker.io, installed with debootstrap if missing) with
#               --storage-driver=vfs --iptables=false --bridge=none and its data, exec root,
#               pid file and socket under $WORK/engine, stopped by its pid at exit;
#   2. base     debian:12, if absent: debootstrap --variant=minbase bookworm | docker import;
#   3. clone    two clones of this checkout's HEAD (uncommitted changes are not in them):
#               clean/, and stale/ with a build/CMakeCache.txt naming another folder;
#   4. context  both builders (legacy; BuildKit if the client has it) see no build/ in stale/;
#   5. build    docker build --network host -f docker/Dockerfile -t $IMAGE . in clean/;
#   6. stale    the same build in stale/ (the image cache makes it quick; same image id);
#   7. live     docker run --network none $IMAGE live: 5 windows of the bundled scenario;
#   8. cosim    docker/compose.yaml's co-simulation (sumo server, cosim-client as TraCI
#               client 1, uabs live --connect sumo:8813 as client 2, 5 windows), with
#               docker compose or docker-compose; without either, the same containers with
#               plain docker run on a user-defined network, as the compose file describes.
# Exits non-zero on the first failure (naming the phase and its log); prints each phase's
# time and a summary. Every step has a timeout. Usage: bash tools/docker_smoke.sh
# Settings (environment):
#   UABS_DOCKER_WORK     work folder (engine, logs, clones; default /var/tmp/uabs-docker-smoke;
#                        the engine's image cache stays there for the next run)
#   UABS_DOCKER_IMAGE    image tag (default uabs:smoke)
#   UABS_DOCKER_BUILD_TIMEOUT  seconds for one image build (default 14400: 45 min measured
#                        on 2 shared cores, and the dependency layer needs the network)
#   UABS_DOCKER_RUN_TIMEOUT    seconds for the live smoke and for the co-simulation (1800:
#                        with vfs, every container start copies the 2.8 GB image, 3 min here)
#   UABS_DEBIAN_MIRROR   debootstrap's mirror (default http://deb.debian.org/debian)
#   UABS_DOCKER_PHASES   the phases to run (default all: "engine base clone context build
#                        stale live cosim"); live and cosim need the image, cosim the clone
#   UABS_DOCKER_COMPOSE  auto (default: docker compose, else docker-compose, else docker run)
#                        or none (the co-simulation with plain docker run)
#   DOCKER               the docker client (default docker); DOCKER_HOST an engine to use
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && git rev-parse --show-toplevel)
WORK=${UABS_DOCKER_WORK:-/var/tmp/uabs-docker-smoke}
IMAGE=${UABS_DOCKER_IMAGE:-uabs:smoke}
T_BUILD=${UABS_DOCKER_BUILD_TIMEOUT:-14400}
T_RUN=${UABS_DOCKER_RUN_TIMEOUT:-1800}
T_SETUP=1800                       # apt-get, debootstrap, import
MIRROR=${UABS_DEBIAN_MIRROR:-http://deb.debian.org/debian}
DOCKER=${DOCKER:-docker}
WINDOWS=5
SCENARIO=/opt/uabs/sumo_scenarios/default/default.sumocfg   # bundled, inside the image
PROJECT=uabssmoke$$                # compose project / network prefix of this run
LOGS=$WORK/logs
PHASES=${UABS_DOCKER_PHASES:-engine base clone context build stale live cosim}
COMPOSE_MODE=${UABS_DOCKER_COMPOSE:-auto}
export DOCKER_BUILDKIT=${DOCKER_BUILDKIT:-0}   # the legacy builder (Debian's docker.io default)

OWN_DOCKERD=""                     # pid of the dockerd this run started
OWN_CONTAINERD=""                  # and of the containerd that dockerd started
SRC=""                             # this run's clones
NAMED=()                           # containers this run named
STARTED_RUNS=""                    # set once live or cosim may have made containers
IDS=""                             # the co-simulation's containers: sumo, cosim-client, uabs-live
COMPOSE=()                         # the compose command, when there is one
PHASE=setup PHASE_T0=$SECONDS
TIMES=()

say() { echo "docker_smoke: $*"; }
fail() {
  say "FAILED in phase $PHASE after $((SECONDS - PHASE_T0)) s: $*" >&2
  exit 1
}
phase() {                          # phase NAME FUNCTION: run it, print its time
  PHASE=$1 PHASE_T0=$SECONDS
  case " $PHASES " in *" $1 "*) ;; *) say "== $1: skipped (UABS_DOCKER_PHASES)"; return ;; esac
  say "== $1"
  "$2"
  TIMES+=("$1 $((SECONDS - PHASE_T0))")
  say "== $1: ok in $((SECONDS - PHASE_T0)) s"
}
tail_log() { [ -f "$1" ] && tail -n "${2:-20}" "$1" | sed 's/^/    | /' >&2; true; }
dk() { "$DOCKER" "$@"; }

remove_ours() {                    # the co-simulation's and the named containers, its network, volumes
  local log=$LOGS/cleanup.log left
  if [ ${#COMPOSE[@]} -gt 0 ] && [ -n "$SRC" ] && [ -d "$SRC/clean" ]; then
    (cd "$SRC/clean" && timeout 1200 "${COMPOSE[@]}" -p "$PROJECT" -f docker/compose.yaml \
      --profile cosim down -v) >>"$log" 2>&1
  fi
  # What compose left (a vfs delete is slow: a timeout leaves "Dead" containers) and ours:
  left=$(timeout 60 "$DOCKER" ps -aq --filter "label=com.docker.compose.project=$PROJECT")
  for c in $left "${NAMED[@]}"; do timeout 1200 "$DOCKER" rm -f -v "$c" >>"$log" 2>&1; done
  timeout 60 "$DOCKER" network rm "${PROJECT}_default" >>"$log" 2>&1
  timeout 60 "$DOCKER" volume rm "${PROJECT}_uabs-live-state" "${PROJECT}_uabs-state" >>"$log" 2>&1
  left="$(timeout 60 "$DOCKER" ps -aq --filter "name=$PROJECT")$(timeout 60 "$DOCKER" volume ls -q \
    --filter "name=$PROJECT")$(timeout 60 "$DOCKER" network ls -q --filter "name=$PROJECT")"
  [ -z "$left" ] || say "warning: containers, volumes or networks named $PROJECT* left in the engine ($log)"
}

cleanup() {
  local rc=$?
  set +e
  if [ -n "$STARTED_RUNS" ]; then
    : >"$LOGS/cleanup.log"
    remove_ours
  fi
  [ -n "$SRC" ] && rm -rf "$SRC"
  if [ -n "$OWN_DOCKERD" ]; then
    kill -TERM "$OWN_DOCKERD" 2>/dev/null   # it stops its containers and its containerd
    for _ in $(seq 240); do kill -0 "$OWN_DOCKERD" 2>/dev/null || break; sleep 0.5; done
    kill -0 "$OWN_DOCKERD" 2>/dev/null && kill -KILL "$OWN_DOCKERD"
    if [ -n "$OWN_CONTAINERD" ] && kill -0 "$OWN_CONTAINERD" 2>/dev/null; then
      sleep 5; kill -TERM "$OWN_CONTAINERD" 2>/dev/null   # left behind by a killed dockerd
    fi
    say "stopped our dockerd (pid $OWN_DOCKERD)"
  fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# --- 1. engine ---------------------------------------------------------------------------
install_missing() {                # install_missing COMMAND PACKAGE ...
  local missing=() i
  for ((i = 1; i < $#; i += 2)); do
    local cmd=${!i} j=$((i + 1))
    command -v "$cmd" >/dev/null 2>&1 || missing+=("${!j}")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  [ "$(id -u)" -eq 0 ] || fail "missing ${missing[*]} and not root"
  say "installing ${missing[*]} (apt-get)"
  timeout "$T_SETUP" env DEBIAN_FRONTEND=noninteractive apt-get update -qq >"$LOGS/apt.log" 2>&1 &&
    timeout "$T_SETUP" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" \
      >>"$LOGS/apt.log" 2>&1 || { tail_log "$LOGS/apt.log"; fail "apt-get install ${missing[*]}"; }
}

engine() {
  if [ -n "${DOCKER_HOST:-}" ]; then
    timeout 30 "$DOCKER" info >/dev/null 2>&1 || fail "DOCKER_HOST=$DOCKER_HOST does not answer"
    say "using the running engine at $DOCKER_HOST (not stopped at exit)"
    install_missing debootstrap debootstrap
    return
  fi
  [ "$(id -u)" -eq 0 ] || fail "no DOCKER_HOST given and not root: cannot start a dockerd"
  install_missing dockerd docker.io debootstrap debootstrap
  command -v "$DOCKER" >/dev/null 2>&1 || fail "no docker client '$DOCKER'"
  local e=$WORK/engine
  local sock=$e/docker.sock
  [ ${#sock} -lt 100 ] || fail "socket path $sock too long for a unix socket; set UABS_DOCKER_WORK"
  if [ -f "$e/dockerd.pid" ] && kill -0 "$(cat "$e/dockerd.pid")" 2>/dev/null; then
    fail "a dockerd (pid $(cat "$e/dockerd.pid")) already runs on $e: stop it, or give DOCKER_HOST=unix://$sock"
  fi
  mkdir -p "$e/data" "$e/exec"
  dockerd --storage-driver=vfs --iptables=false --bridge=none \
    --data-root "$e/data" --exec-root "$e/exec" --pidfile "$e/dockerd.pid" \
    -H "unix://$sock" >"$LOGS/dockerd.log" 2>&1 &
  OWN_DOCKERD=$!
  export DOCKER_HOST=unix://$sock
  for _ in $(seq 120); do
    kill -0 "$OWN_DOCKERD" 2>/dev/null || { OWN_DOCKERD=""; tail_log "$LOGS/dockerd.log"; fail "dockerd exited"; }
    timeout 10 "$DOCKER" info >/dev/null 2>&1 && break
    sleep 0.5
  done
  timeout 10 "$DOCKER" info >/dev/null 2>&1 || { tail_log "$LOGS/dockerd.log"; fail "dockerd does not answer on $sock"; }
  OWN_CONTAINERD=$(cat "$e/exec/containerd/containerd.pid" 2>/dev/null || true)
  say "started dockerd (pid $OWN_DOCKERD, containerd ${OWN_CONTAINERD:-?}, $(dk version --format '{{.Server.Version}}'), vfs, data in $e/data)"
}

# --- 2. base -----------------------------------------------------------------------------
base() {
  if dk image inspect debian:12 >/dev/null 2>&1; then
    say "debian:12 present"
    return
  fi
  local r=$WORK/rootfs
  rm -rf "$r"
  say "debootstrap --variant=minbase bookworm ($MIRROR)"
  timeout "$T_SETUP" debootstrap --variant=minbase bookworm "$r" "$MIRROR" >"$LOGS/debootstrap.log" 2>&1 ||
    { tail_log "$LOGS/debootstrap.log"; fail "debootstrap"; }
  tar -C "$r" -c . | timeout "$T_SETUP" "$DOCKER" import -c 'CMD ["bash"]' - debian:12 >/dev/null ||
    fail "docker import"
  rm -rf "$r"
  say "debian:12 imported"
}

# --- 3. clone ----------------------------------------------------------------------------
clone() {
  local head
  head=$(git -C "$ROOT" rev-parse HEAD)
  [ -z "$(git -C "$ROOT" status --porcelain --untracked-files=no)" ] ||
    say "warning: uncommitted changes in $ROOT are not in the image (it builds HEAD $head)"
  SRC=$(mktemp -d "$WORK/src.XXXXXX")
  for d in clean stale; do
    git clone -q --no-hardlinks "$ROOT" "$SRC/$d" && git -C "$SRC/$d" checkout -q --detach "$head" ||
      fail "git clone of $ROOT"
  done
  # A checkout that has been built elsewhere: cmake stops on such a cache if it reaches the image.
  mkdir -p "$SRC/stale/build/CMakeFiles" "$SRC/stale/build-debug"
  cat >"$SRC/stale/build/CMakeCache.txt" <<'EOF'
# This is the CMakeCache file (stale: made by tools/docker_smoke.sh).
CMAKE_CACHEFILE_DIR:INTERNAL=/home/someone/uabs/build
CMAKE_HOME_DIRECTORY:INTERNAL=/home/someone/uabs
CMAKE_BUILD_TYPE:STRING=Debug
EOF
  echo stale >"$SRC/stale/build-debug/uabs"
  say "HEAD $(git -C "$ROOT" log --oneline -1 | cut -c1-70)"
}

# --- 4. context --------------------------------------------------------------------------
probe_build() {                    # probe_build CLIENT BUILDKIT: 0 ok, 1 build/ seen, 2 no builder
  local out
  out=$(cd "$SRC/stale" && printf '%s\n' 'FROM debian:12' 'COPY . /ctx' \
    'RUN test -f /ctx/CMakeLists.txt && test ! -e /ctx/build && test ! -e /ctx/build-debug' |
    DOCKER_BUILDKIT=$2 timeout 600 "$1" build --network none --force-rm -q -f - . 2>&1) && {
    dk rmi -f "$(echo "$out" | tail -n 1)" >/dev/null 2>&1
    return 0
  }
  echo "$out" >>"$LOGS/context.log"
  echo "$out" | grep -q -i "buildx\|buildkit.*not\|unknown flag" && return 2
  return 1
}

context() {
  : >"$LOGS/context.log"
  probe_build "$DOCKER" 0 || fail "the legacy builder copied build/ into the context ($LOGS/context.log)"
  say "legacy builder: the context of stale/ has no build/, build-debug/"
  local c rc
  for c in "$DOCKER" /usr/bin/docker; do
    command -v "$c" >/dev/null 2>&1 || continue
    rc=0
    probe_build "$c" 1 || rc=$?
    case $rc in
      0) say "BuildKit ($c): the context of stale/ has no build/, build-debug/"; return ;;
      1) fail "BuildKit copied build/ into the context ($LOGS/context.log)" ;;
    esac
  done
  say "BuildKit: not available with this client (no buildx), not checked"
}

# --- 5, 6. build -------------------------------------------------------------------------
build_in() {                       # build_in DIR TAG LOG
  (cd "$1" && timeout "$T_BUILD" "$DOCKER" build --network host -f docker/Dockerfile -t "$2" .) \
    >"$3" 2>&1 || { tail_log "$3" 30; fail "docker build in $1 (log $3)"; }
  say "built $2 ($(dk image inspect -f '{{.Id}}' "$2" | cut -c8-19), $(grep -c 'Using cache' "$3") steps from cache)"
}
build_clean() { build_in "$SRC/clean" "$IMAGE" "$LOGS/build-clean.log"; }
build_stale() {
  build_in "$SRC/stale" "$IMAGE-stale" "$LOGS/build-stale.log"
  local a b
  a=$(dk image inspect -f '{{.Id}}' "$IMAGE") b=$(dk image inspect -f '{{.Id}}' "$IMAGE-stale")
  if [ "$a" = "$b" ]; then say "same image as from clean/: build/ did not reach the context"
  else say "note: a different image id than from clean/ (a step was not cached)"; fi
  dk rmi "$IMAGE-stale" >/dev/null || true
}

# --- 7. live -----------------------------------------------------------------------------
check_windows() {                  # check_windows FILE LOG
  local n
  n=$(wc -l <"$1" 2>/dev/null || echo 0)
  [ "$n" -eq "$WINDOWS" ] || { tail_log "$2"; fail "$1 has $n lines, not $WINDOWS"; }
  say "$WINDOWS windows in windows.jsonl: $(tail -n 1 "$2")"
}

need_image() {
  dk image inspect "$IMAGE" >/dev/null 2>&1 || fail "no image $IMAGE in the engine: run the build phase first"
  STARTED_RUNS=1
}

live() {
  local state=$WORK/run/live-state name=${PROJECT}_live
  need_image
  rm -rf "$state" && mkdir -p "$state"
  NAMED+=("$name")
  timeout "$T_RUN" "$DOCKER" run --pull never --rm --name "$name" --network none -v "$state:/state" "$IMAGE" \
    live --state /state --sumocfg "$SCENARIO" --windows "$WINDOWS" >"$LOGS/live.log" 2>&1 ||
    { tail_log "$LOGS/live.log"; fail "uabs live in the container (log $LOGS/live.log)"; }
  check_windows "$state/live/windows.jsonl" "$LOGS/live.log"
}

# --- 8. cosim ----------------------------------------------------------------------------
find_compose() {
  case $COMPOSE_MODE in
    none) return ;;
    auto) ;;
    *) fail "UABS_DOCKER_COMPOSE=$COMPOSE_MODE: give auto or none" ;;
  esac
  if timeout 30 "$DOCKER" compose version >/dev/null 2>&1; then COMPOSE=("$DOCKER" compose)
  elif command -v docker-compose >/dev/null 2>&1 && timeout 30 docker-compose version >/dev/null 2>&1; then
    COMPOSE=(docker-compose)
  fi
}

cosim_up_compose() {
  (cd "$SRC/clean" && UABS_IMAGE=$IMAGE UABS_LIVE_WINDOWS=$WINDOWS timeout "$T_RUN" "${COMPOSE[@]}" \
    -p "$PROJECT" -f docker/compose.yaml --profile cosim up -d --no-build sumo cosim-client uabs-live) \
    >"$LOGS/cosim-up.log" 2>&1 || { tail_log "$LOGS/cosim-up.log"; fail "compose up (log $LOGS/cosim-up.log)"; }
  local s
  for s in sumo cosim-client uabs-live; do
    IDS="$IDS $(dk ps -a -q --filter "label=com.docker.compose.project=$PROJECT" \
      --filter "label=com.docker.compose.service=$s")"
  done
}

cosim_up_plain() {                 # the compose file's three services with docker run
  local net=${PROJECT}_default vol=${PROJECT}_uabs-live-state
  dk network create "$net" >/dev/null || fail "docker network create $net"
  dk volume create "$vol" >/dev/null || fail "docker volume create $vol"
  NAMED+=("${PROJECT}_sumo" "${PROJECT}_cosim-client" "${PROJECT}_uabs-live")
  local out=$LOGS/cosim-up.log
  IDS="$(dk run --pull never -d --name "${PROJECT}_sumo" --network "$net" --network-alias sumo --entrypoint sumo \
    "$IMAGE" -c "$SCENARIO" --remote-port 8813 --num-clients 2 2>>"$out")" || fail "docker run sumo ($out)"
  IDS="$IDS $(dk run --pull never -d --name "${PROJECT}_cosim-client" --network "$net" --entrypoint python3 "$IMAGE" \
    /opt/uabs/tools/cosim_client.py --host sumo --port 8813 --order 1 2>>"$out")" || fail "docker run cosim-client"
  IDS="$IDS $(dk run --pull never -d --name "${PROJECT}_uabs-live" --network "$net" -v "$vol:/state" "$IMAGE" \
    live --state /state --connect sumo:8813 --client-order 2 --windows "$WINDOWS" 2>>"$out")" ||
    fail "docker run uabs-live ($out)"
}

cosim() {
  need_image
  find_compose
  if [ ${#COMPOSE[@]} -gt 0 ]; then
    say "with ${COMPOSE[*]} ($("${COMPOSE[@]}" version --short 2>/dev/null || echo '?'))"
    cosim_up_compose
  else
    say "no docker compose / docker-compose: the compose file's services with docker run"
    cosim_up_plain
  fi
  local names=(sumo cosim-client uabs-live) i=0 id rc deadline=$((SECONDS + T_RUN)) bad=""
  set -- $IDS
  [ $# -eq 3 ] || fail "expected 3 containers, got: $IDS"
  for id in $IDS; do
    rc=$(timeout $((deadline > SECONDS ? deadline - SECONDS : 1)) "$DOCKER" wait "$id") || rc=timeout
    dk logs "$id" >"$LOGS/cosim-${names[$i]}.log" 2>&1
    say "${names[$i]}: exit $rc, $(tail -n 1 "$LOGS/cosim-${names[$i]}.log" | grep . || echo '(no output)')"
    [ "$rc" = 0 ] || bad="$bad ${names[$i]}"
    i=$((i + 1))
  done
  [ -z "$bad" ] || fail "did not end with exit 0:$bad (logs $LOGS/cosim-*.log)"
  id=$3
  dk cp "$id:/state/live/windows.jsonl" "$WORK/run/cosim-windows.jsonl" || fail "docker cp windows.jsonl"
  check_windows "$WORK/run/cosim-windows.jsonl" "$LOGS/cosim-uabs-live.log"
  grep -q "^cosim_client: done: " "$LOGS/cosim-cosim-client.log" || fail "cosim-client did not step to the end"
}

# -----------------------------------------------------------------------------------------
mkdir -p "$LOGS" "$WORK/run"
T0=$SECONDS
say "work folder $WORK, image $IMAGE, logs in $LOGS"
phase engine engine
phase base base
phase clone clone
phase context context
phase build build_clean
phase stale build_stale
phase live live
phase cosim cosim
PHASE=finished
say "all phases passed in $((SECONDS - T0)) s:"
for t in "${TIMES[@]}"; do printf '  %-8s %6s s\n' $t; done | tee "$LOGS/times.txt"
