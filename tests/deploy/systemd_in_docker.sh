#!/usr/bin/env bash
# The systemd units under a real systemd (252, Debian 12's): the uavplan image
# plus systemd, booted in a container with loopback only. The services run
# as deploy/systemd has them, with their DDS Security drop-ins (each loads
# its bundle with LoadCredential=, secure-profile renders its profile), and
# a GCS client with its own bundle plans through them. Then one planner
# without AF_NETLINK: getifaddrs fails and it never joins the pool.
# Part of deploy.compose (compose_test.sh calls it with its dockerd running
# and the uavplan image built); it removes its container.
# usage: systemd_in_docker.sh SOURCE_DIR CONTAINER_NAME
set -euo pipefail
src=$1 name=$2
work=$(mktemp -d /tmp/uavplan-systemd.XXXXXX)
image=uavplan-systemd
fail() {
  echo "FAIL (systemd): $*" >&2
  docker exec "$name" sh -c 'journalctl --no-pager -n 25 | cut -c1-240' >&2 2>/dev/null || true
  exit 1
}
cleanup() { docker rm -f "$name" >/dev/null 2>&1 || true; rm -rf "$work"; }
trap cleanup EXIT

# The image: uavplan's, plus systemd from Debian's archive.
printf 'FROM uavplan\nRUN apt-get update -qq && apt-get install -y -qq --no-install-recommends systemd systemd-sysv >/dev/null \\\n && apt-get clean && rm -rf /var/lib/apt/lists/*\nENTRYPOINT []\nCMD ["/lib/systemd/systemd"]\n' \
  >"$work/Dockerfile"
docker build -q -t "$image" "$work" >"$work/build.log" 2>&1 || { tail -20 "$work/build.log" >&2; fail "the systemd image did not build"; }

"$src/deploy/security/make-security" "$work/sec" gcs:gcs world-model:world-model estimator:estimator \
  comparator:comparator planner:planner >/dev/null
# systemd as PID 1 needs mounts (CAP_SYS_ADMIN) and its cgroups; no network but loopback.
docker run -d --name "$name" --network none --cap-add SYS_ADMIN --security-opt seccomp=unconfined \
  --security-opt apparmor=unconfined --cgroupns=host -v /sys/fs/cgroup:/sys/fs/cgroup:rw \
  --tmpfs /run --tmpfs /run/lock --tmpfs /tmp -v "$src/deploy:/src/deploy:ro" -v "$work/sec:/sec:ro" \
  "$image" >/dev/null || fail "the systemd container did not start"
for _ in $(seq 1 50); do
  state=$(docker exec "$name" systemctl is-system-running 2>/dev/null || true)
  case $state in running | degraded) break ;; esac
  sleep 0.2
done
# As on a host: mounts propagate (Docker makes them private), or systemd's
# credentials mount never reaches the services.
docker exec "$name" sh -c 'mount --make-rshared / && mount --make-rshared /run' || fail "mount propagation"

# The install of docs/deployment.md, on one host, with loopback-udp.xml.
docker exec "$name" sh -ec '
  for b in /opt/uavplan/build/bin/uavplan*; do ln -sf "$b" /usr/local/bin/; done
  install -d /usr/local/lib/uavplan /etc/uavplan
  install -m 755 /src/deploy/render-profile /src/deploy/systemd/secure-profile /usr/local/lib/uavplan/
  install -m 644 /src/deploy/systemd/*.service /etc/systemd/system/
  install -m 644 /src/deploy/systemd/uavplan.env /etc/uavplan/uavplan.env
  install -m 644 /opt/uavplan/examples/orchard.yaml /etc/uavplan/mission.yaml
  /src/deploy/render-profile /src/deploy/fastdds/loopback-udp.xml > /etc/uavplan/profile.xml
  for b in world-model estimator comparator planner gcs; do
    install -d -m 700 /etc/uavplan/security/$b && install -m 600 /sec/$b/* /etc/uavplan/security/$b/
  done
  cp -r /src/deploy/systemd/security/*.service.d /etc/systemd/system/
  systemctl daemon-reload' || fail "install"
units="uavplan-world-model uavplan-energy-estimator uavplan-comparator uavplan-planner@1 uavplan-planner@2"
docker exec "$name" systemctl start $units || fail "systemctl start"
sleep 2
active=$(docker exec "$name" systemctl is-active $units | tr '\n' ' ' || true)
[ "$active" = "active active active active active " ] || fail "units: $active"
docker exec "$name" sh -c 'pid=$(systemctl show -p MainPID --value uavplan-planner@1)
  grep -E "^(Uid|CapEff|NoNewPrivs|Seccomp):" /proc/$pid/status' >"$work/status" || fail "planner process"
grep -q "^CapEff:[[:space:]]*0*$" "$work/status" && grep -q "^NoNewPrivs:[[:space:]]*1" "$work/status" &&
  grep -q "^Seccomp:[[:space:]]*2" "$work/status" && ! grep -q "^Uid:[[:space:]]*0[[:space:]]" "$work/status" ||
  fail "the planner runs with: $(tr '\n' ' ' <"$work/status")"
echo "  systemd: $units active (secured); planner@1: $(tr -s '\t\n' '  ' <"$work/status")"

# The GCS client, with the gcs bundle (secure-profile by hand), plans through them.
client='cd /opt/uavplan && CREDENTIALS_DIRECTORY=/etc/uavplan/security/gcs UAVPLAN_PROFILE=/etc/uavplan/profile.xml \
  /usr/local/lib/uavplan/secure-profile /root/gcs && p="--domain 42 --profile /root/gcs/profile.xml"'
docker exec "$name" sh -c "$client"' && uavplan status --wait-planners 2 --wait 60 $p >/dev/null &&
  uavplan plan examples/orchard.yaml --via dds $p --out /tmp/plan >/dev/null &&
  python3 -c "import json; r = json.load(open(\"/tmp/plan/result.json\")); assert r[\"flyable\"] and r[\"islands\"] == 4, r[\"islands\"]"' \
  >"$work/plan.log" 2>&1 || { cat "$work/plan.log" >&2; fail "no secured plan from 4 islands through the units"; }
echo "  systemd: the secured client planned the orchard on the 4 islands of uavplan-planner@1 and @2"

# Without AF_NETLINK a planner runs but has no interface, and never joins.
docker exec "$name" sh -ec 'mkdir -p /etc/systemd/system/uavplan-planner@2.service.d
  printf "[Service]\nRestrictAddressFamilies=\nRestrictAddressFamilies=AF_INET AF_INET6 AF_UNIX\n" \
    > /etc/systemd/system/uavplan-planner@2.service.d/no-netlink.conf
  systemctl daemon-reload && systemctl restart uavplan-planner@2' || fail "restart without netlink"
sleep 3
docker exec "$name" sh -c "$client"' && uavplan status --listen 3 $p' >"$work/nonetlink.log" 2>&1 || true
docker exec "$name" journalctl --no-pager -u uavplan-planner@2 >"$work/journal.log" 2>&1 || true
grep -q "1 planner(s), 2 island(s)" "$work/nonetlink.log" && grep -q "getifaddrs" "$work/journal.log" ||
  { cat "$work/nonetlink.log" >&2; fail "a planner without AF_NETLINK: expected it to stay out of the pool"; }
echo "  systemd: without AF_NETLINK, uavplan-planner@2 logs '$(grep -o "getifaddrs: .*" "$work/journal.log" | head -1)' and is not in the pool"

# The same units without DDS Security: the drop-ins gone, the plain profile.
docker exec "$name" sh -ec "rm -rf /etc/systemd/system/uavplan-*.service.d && systemctl daemon-reload &&
  systemctl restart $units" || fail "restart without security"
sleep 2
active=$(docker exec "$name" systemctl is-active $units | tr '\n' ' ' || true)
[ "$active" = "active active active active active " ] || fail "plain units: $active"
docker exec "$name" sh -c 'cd /opt/uavplan && p="--domain 42 --profile /etc/uavplan/profile.xml" &&
  uavplan status --wait-planners 2 --wait 60 $p >/dev/null &&
  uavplan plan examples/orchard.yaml --via dds $p --out /tmp/plain >/dev/null &&
  python3 -c "import json; r = json.load(open(\"/tmp/plain/result.json\")); assert r[\"flyable\"] and r[\"islands\"] == 4, r[\"islands\"]"' \
  >"$work/plain.log" 2>&1 || { cat "$work/plain.log" >&2; fail "no plain plan from 4 islands through the units"; }
echo "  systemd: without security, the units planned the orchard on 4 islands too"
