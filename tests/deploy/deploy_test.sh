#!/usr/bin/env bash
# Checks of deploy/: the profile renderer and the compose file.
# usage: deploy_test.sh SOURCE_DIR CASE
set -euo pipefail
src=$1 case=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
render="$src/deploy/render-profile"

case $case in
render-profile)
  "$render" "$src/deploy/fastdds/lan.xml" --address 10.9.8.7 > "$work/lan.xml"
  grep -q "<address>10.9.8.7</address>" "$work/lan.xml" || fail "address not filled in"
  ! grep -q GCS_INTERFACE_ADDRESS "$work/lan.xml" || fail "placeholder left"
  grep -q "<type>SHM</type>" "$work/lan.xml" || fail "shared memory dropped without --no-shm"
  "$render" "$src/deploy/fastdds/lan.xml" --address 10.9.8.7 --no-shm > "$work/udp.xml"
  ! grep -q "SHM\|local_shm" "$work/udp.xml" || fail "--no-shm left shared memory in"
  "$render" "$src/deploy/fastdds/discovery-server.xml" --address 10.9.8.7 --server 10.9.8.1 > "$work/ds.xml"
  grep -q "<address>10.9.8.1</address>" "$work/ds.xml" || fail "server address not filled in"
  ! grep -q "SERVER_ADDRESS" "$work/ds.xml" || fail "one --server left the backup server's placeholder in"
  "$render" "$src/deploy/fastdds/discovery-server.xml" --address 10.9.8.7 --server 10.9.8.1 --server 10.9.8.2 > "$work/ds2.xml"
  grep -q "<address>10.9.8.2</address>" "$work/ds2.xml" || fail "backup server address not filled in"
  [ "$(grep -c "RemoteServer prefix" "$work/ds2.xml")" -eq 4 ] || fail "expected 2 servers for clients, 1 for each server"
  python3 -c "import sys, xml.etree.ElementTree as E; [E.parse(f) for f in sys.argv[1:]]" "$work"/*.xml
  set +e
  "$render" "$src/deploy/fastdds/discovery-server.xml" --address 10.9.8.7 2>"$work/err"; a=$?
  "$render" "$src/deploy/fastdds/lan.xml" --address eth0 2>>"$work/err"; b=$?
  set -e
  [ "$a" -eq 2 ] && [ "$b" -eq 2 ] || fail "bad input: exit $a, $b (expected 2, 2)"
  grep -q "give --server" "$work/err" && grep -q "'eth0' is not an IPv4 address" "$work/err" || fail "errors: $(cat "$work/err")"
  ;;
compose-file)
  # No Docker engine runs here; docker-compose checks the file against its schema without one.
  compose=(docker-compose -f "$src/deploy/docker/compose.yaml")
  "${compose[@]}" config -q
  [ "$("${compose[@]}" config --services | sort | tr '\n' ' ')" = "comparator discovery-1 discovery-2 estimator gcs planner world-model " ] ||
    fail "services: $("${compose[@]}" config --services | tr '\n' ' ')"
  "${compose[@]}" config > "$work/config.yaml"
  grep -q "internal: true" "$work/config.yaml" || fail "the network is not internal"
  sh -n "$src/deploy/docker/entrypoint"
  "${compose[@]}" -f "$src/deploy/docker/compose.secure.yaml" config > "$work/secure.yaml"
  [ "$(grep -c "UAVPLAN_IDENTITY" "$work/secure.yaml")" -eq 5 ] || fail "compose.secure.yaml: not every service has an identity"
  ;;
systemd-units)
  # systemd-analyze verify on every unit, with ExecStart pointed at the built binaries (it checks they exist).
  bin=$3
  mkdir -p "$work/units"
  for u in "$src"/deploy/systemd/*.service; do
    sed "s|/usr/local/bin/|$bin/|" "$u" > "$work/units/$(basename "$u")"
  done
  cp "$work/units/uavplan-planner@.service" "$work/units/uavplan-planner@1.service"
  cp "$work/units/uavplan-discovery-server@.service" "$work/units/uavplan-discovery-server@0.service"
  for u in uavplan-world-model uavplan-energy-estimator uavplan-comparator uavplan-planner@1 uavplan-discovery-server@0; do
    systemd-analyze verify --man=no "$work/units/$u.service" > "$work/verify.log" 2>&1 || fail "$u: $(cat "$work/verify.log")"
    [ ! -s "$work/verify.log" ] || fail "$u: systemd-analyze says: $(cat "$work/verify.log")"
  done
  grep -q "^UAVPLAN_DOMAIN=" "$src/deploy/systemd/uavplan.env" || fail "no domain in uavplan.env"
  ;;
*) fail "unknown case $case" ;;
esac
echo "ok: $case"
