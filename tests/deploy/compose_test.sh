#!/usr/bin/env bash
# The docker-compose system test (issue 10): the README's compose command, a
# planner container killed mid-request, and the pool scaled to 3 planners,
# each result checked against in-process planning; the secured compose file
# (issue 19: least privilege per container); and the systemd units under a
# real systemd in a container (systemd_in_docker.sh).
#
# It starts dockerd itself when none answers (and stops it by its PID), makes
# the base image with debootstrap (deploy/docker/base-image) and never asks a
# registry: the build starts only when that image exists. It leaves no
# container, network or volume behind.
# usage: compose_test.sh SOURCE_DIR BIN_DIR [compose | systemd-boot]
#   compose (the default): deploy.compose; systemd-boot: deploy.systemd-boot,
#   the same engine, base image and image, then only the systemd units.
set -euo pipefail
src=$(cd "$1" && pwd) bin=$(cd "$2" && pwd) mode=${3:-compose}
work=$(mktemp -d /tmp/uavplan-compose.XXXXXX)
project=uavplanci$$
base=uavplan-base:bookworm
compose=(docker-compose -p "$project" -f "$src/deploy/docker/compose.yaml")
out=$src/out/compose
dockerd_pid=""
t0=$(date +%s)

say() { echo "[$(($(date +%s) - t0)) s] $*"; }
fail() {
  echo "FAIL: $*" >&2
  "${compose[@]}" logs --no-color --tail 15 >&2 2>/dev/null || true
  exit 1
}

cleanup() {
  "${compose[@]}" down -v --remove-orphans --timeout 5 >/dev/null 2>&1 || true
  docker rm -f "$project-systemd" >/dev/null 2>&1 || true
  if [ -n "$dockerd_pid" ]; then
    kill "$dockerd_pid" 2>/dev/null || true
    for _ in $(seq 1 100); do kill -0 "$dockerd_pid" 2>/dev/null || break; sleep 0.1; done
  fi
  rm -rf "$work"
}
trap cleanup EXIT

"$src/scripts/install-deps" --docker

# A Docker engine: the one running, or one of our own.
if ! docker info >/dev/null 2>&1; then
  dockerd --pidfile "$work/dockerd.pid" >"$work/dockerd.log" 2>&1 &
  dockerd_pid=$!
  for _ in $(seq 1 100); do docker info >/dev/null 2>&1 && break; sleep 0.2; done
  docker info >/dev/null 2>&1 || { tail -20 "$work/dockerd.log" >&2; fail "dockerd did not start"; }
  say "dockerd started, pid $dockerd_pid"
fi

"$src/deploy/docker/base-image" "$base"
docker image inspect "$base" >/dev/null 2>&1 || fail "no base image $base: a build would try a registry"
"${compose[@]}" build --quiet planner || fail "the image did not build"
say "image built: $(docker image inspect -f '{{.Size}}' uavplan | awk '{printf "%.0f MB", $1 / 1e6}')"

# What the image must not carry: a compiler or a JDK.
for tool in g++ gcc cc javac java; do
  ! docker run --rm --network none --entrypoint sh uavplan -c "command -v $tool" >/dev/null ||
    fail "the runtime image has $tool"
done

# The systemd units under a real systemd, in a container of that image.
if [ "$mode" = systemd-boot ]; then
  "$(dirname "$0")/systemd_in_docker.sh" "$src" "$project-systemd" || fail "the systemd units"
  say "systemd units: plain and secured services and clients under systemd 252, and no pool member without AF_NETLINK"
  # The last of the two Docker tests: no image of the test's own, and no
  # dangling build stage (1.8 GB), is left behind.
  docker rmi -f uavplan-systemd >/dev/null 2>&1 || true
  docker image prune -f >/dev/null 2>&1 || true
  exit 0
fi

# The islands of one run, as in process: the same result for the same seed.
same_as_in_process() { # DIR ISLANDS
  "$bin/uavplan" plan "$src/examples/orchard.yaml" --islands "$2" --out "$work/local-$2" >/dev/null 2>&1 || true
  python3 - "$1/result.json" "$work/local-$2/result.json" "$2" <<'EOF' || fail "$1 differs from in-process planning"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["flyable"], "not flyable"
assert a["islands"] == int(sys.argv[3]), f"{a['islands']} islands, expected {sys.argv[3]}"
for key in ("waypoints_enu", "J_total", "convergence"):
    assert a[key] == b[key], f"{key}: compose {a[key]} vs in process {b[key]}"
print(f"  J_total {a['J_total']:.3f} from {a['islands']} islands, flyable, same as in process")
EOF
}

gcs_plan() { # SUBDIR PLANNERS [plan options...]
  # The gcs service's entrypoint is `sh -c`: the arguments follow the script
  # as its positional parameters, never pasted into it.
  "${compose[@]}" run --rm -T -e UAVPLAN_PLANNERS="$2" gcs '
    run=/opt/uavplan/deploy/docker/entrypoint dir=$1 planners=$2
    shift 2
    "$run" uavplan status --wait-planners "$planners" --wait 60 >/dev/null &&
      exec "$run" uavplan plan examples/orchard.yaml --via dds --out "/out/$dir" "$@"' gcs-plan "$@"
}

# 1. The README's command.
rm -rf "$out"
mkdir -p "$out"
"${compose[@]}" up --abort-on-container-exit --exit-code-from gcs >"$work/up.log" 2>&1 ||
  { tail -30 "$work/up.log" >&2; fail "the README command failed"; }
say "README command: gcs exited 0"
[ -f "$out/mission.waypoints" ] && [ -f "$out/comparison.json" ] || fail "no mission.waypoints or comparison.json"
same_as_in_process "$out" 4
"${compose[@]}" down -v --timeout 5 >/dev/null 2>&1

# 2. A planner container killed mid-request: the answer comes from the other.
services=(discovery-1 discovery-2 world-model estimator comparator planner)
"${compose[@]}" up -d "${services[@]}" >/dev/null 2>&1 || fail "up -d"
gcs_plan kill 2 --iterations 10000 >"$work/kill.log" 2>&1 &
client=$!
victim=$("${compose[@]}" ps -q planner | tail -1)
for _ in $(seq 1 300); do
  docker logs "$victim" 2>&1 | grep -q "request .*: islands" && break
  sleep 0.1
done
docker logs "$victim" 2>&1 | grep -q "request .*: islands" || fail "the planner never took the request"
sleep 0.3
docker kill "$victim" >/dev/null
wait "$client" || { cat "$work/kill.log" >&2; fail "no answer after a planner was killed"; }
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['islands'] == 2, r['islands']" \
  "$out/kill/result.json" || fail "expected the 2 islands of the surviving planner"
say "planner container killed mid-request: answered from the other's 2 islands"

# 3. Scaled to 3 planners: 6 islands, the same result as 6 in process. A
#    request gets the islands it asks for (the orchard's 4 by default), at
#    most the pool's: this one asks for the 6 the scaled pool has.
"${compose[@]}" up -d --scale planner=3 "${services[@]}" >/dev/null 2>&1 || fail "up --scale planner=3"
gcs_plan scaled 3 --islands 6 >"$work/scaled.log" 2>&1 || { cat "$work/scaled.log" >&2; fail "plan with 3 planners"; }
same_as_in_process "$out/scaled" 6
say "scaled to 3 planners"

"${compose[@]}" down -v --remove-orphans --timeout 5 >/dev/null 2>&1

# 4. With DDS Security (compose.secure.yaml): the same plan, every container
#    with its own identity and its role's permissions, as user 10001 with a
#    read-only root, no capabilities and its own bundle only.
rm -rf "$src/out/security" "$out"
"$src/deploy/security/make-security" --owner 10001:10001 "$src/out/security" gcs:gcs world-model:world-model \
  estimator:estimator comparator:comparator planner:planner >/dev/null
install -d -o 10001 -g 10001 "$out"
secure=("${compose[@]}" -f "$src/deploy/docker/compose.secure.yaml")
"${secure[@]}" up --abort-on-container-exit --exit-code-from gcs >"$work/secure.log" 2>&1 ||
  { tail -30 "$work/secure.log" >&2; fail "the secured compose run failed"; }
same_as_in_process "$out" 4
say "secured: the same plan with DDS Security"
"${secure[@]}" down -v --remove-orphans --timeout 5 >/dev/null 2>&1

# Inside a running planner container: not root, no capabilities, a read-only
# root; its own key and no other (no ca.key, no other identity's bundle); and
# a world pushed with its identity is refused by access control.
"${secure[@]}" up -d world-model estimator comparator planner >/dev/null 2>&1 || fail "secured up -d"
for _ in $(seq 1 100); do
  "${secure[@]}" logs --no-color world-model 2>&1 | grep -q "serving world" && break
  sleep 0.2
done
"${secure[@]}" exec -T planner sh -c '
  echo "uid $(id -u)"
  grep "^CapEff:" /proc/self/status
  touch /opt/uavplan/x 2>/dev/null && echo "root file system writable"
  echo "security: $(ls /security | tr "\n" " ")"
  find / \( -path /proc -o -path /sys \) -prune -o \( -name "*.key" -o -name "key.pem" -o -name "*.srl" \) -print 2>/dev/null
  true' >"$work/inside.log" 2>&1 || { cat "$work/inside.log" >&2; fail "exec in the planner container"; }
cat "$work/inside.log" | sed 's/^/  planner container: /'
grep -qx "uid 10001" "$work/inside.log" || fail "the planner container runs as $(grep uid "$work/inside.log")"
grep -q "^CapEff:[[:space:]]*0*$" "$work/inside.log" || fail "the planner container has capabilities"
! grep -q "root file system writable" "$work/inside.log" || fail "the planner container's root is writable"
grep -qx "security: ca.pem governance.p7s planner " "$work/inside.log" || fail "the planner container sees other bundles"
[ "$(grep -c "key" "$work/inside.log")" -eq 1 ] && grep -qx "/security/planner/key.pem" "$work/inside.log" ||
  fail "the planner container sees keys other than its own: $(grep key "$work/inside.log")"
set +e
"${secure[@]}" exec -T planner /opt/uavplan/deploy/docker/entrypoint uavplan plan examples/enu-field.yaml --via dds \
  --out /tmp/push >"$work/push.log" 2>&1
push=$?
set -e
[ "$push" -ne 0 ] && grep -q "access control refused" "$work/push.log" && grep -q "uavplan/world/set" "$work/push.log" ||
  { cat "$work/push.log" >&2; fail "the planner's identity pushed a world (exit $push)"; }
say "planner container: $(grep -o "cannot create a writer on uavplan/world/set.*" "$work/push.log" | head -1)"
served=$("${secure[@]}" logs --no-color world-model 2>&1 | grep -c "serving world\|rejected world" || true)
[ "$served" -eq 1 ] || fail "the world model took a push ($served world lines)"
"${secure[@]}" down -v --remove-orphans --timeout 5 >/dev/null 2>&1
say "secured: own bundle only, non-root, read-only, no capabilities; a planner's world push refused"

left=$(docker ps -aq --filter "label=com.docker.compose.project=$project"
  docker network ls -q --filter "label=com.docker.compose.project=$project"
  docker volume ls -q --filter "label=com.docker.compose.project=$project")
[ -z "$left" ] || fail "left behind: $left"
say "ok: compose (nothing left behind)"
