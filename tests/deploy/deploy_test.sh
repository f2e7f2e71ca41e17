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
  # --peer: simple discovery by unicast. Every participant profile gets one
  # list of initial peers, the addresses as given and in order; none without --peer.
  "$render" "$src/deploy/fastdds/lan.xml" --address 10.9.8.7 --peer 10.9.8.1 --peer 10.9.8.2 > "$work/peers.xml"
  cat > "$work/peers.py" <<'PY'
import sys, xml.etree.ElementTree as ET
NS = "{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}"
path, want = sys.argv[1], sys.argv[2:]
participants = list(ET.parse(path).getroot().iter(NS + "participant"))
bad = [] if participants else [f"{path}: no participant profile"]
for p in participants:
    lists = p.findall(f"{NS}rtps/{NS}builtin/{NS}initialPeersList")
    got = [[a.text for a in l.findall(f"{NS}locator/{NS}udpv4/{NS}address")] for l in lists]
    if got != ([want] if want else []):
        bad.append(f"{path}: participant {p.get('profile_name')}: initial peers {got}, expected {[want] if want else []}")
if bad:
    sys.exit("\n".join(bad))
PY
  python3 "$work/peers.py" "$work/peers.xml" 10.9.8.1 10.9.8.2 || fail "--peer: the unicast peers are not as given"
  python3 "$work/peers.py" "$work/lan.xml" || fail "peers without --peer"
  # A profile of the user's own without <builtin> gets one (it used to get
  # no peers, silently); the loopback profile's own peer list is extended.
  printf '%s\n' '<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>' \
    '<participant profile_name="own" is_default_profile="true"><rtps><name>own</name></rtps></participant>' \
    '<participant profile_name="bare"/></profiles></dds>' > "$work/own.xml"
  "$render" "$work/own.xml" --peer 10.9.8.1 > "$work/own-peers.xml"
  python3 "$work/peers.py" "$work/own-peers.xml" 10.9.8.1 || fail "--peer on a profile without <builtin>"
  "$render" "$src/deploy/fastdds/loopback-udp.xml" --peer 10.9.8.1 > "$work/lo-peers.xml"
  python3 "$work/peers.py" "$work/lo-peers.xml" 127.0.0.1 10.9.8.1 || fail "--peer on the loopback profile"
  # --security DIR --identity NAME (docs/security.md): every participant
  # profile gets the nine DDS Security properties once, each file a file://
  # URI of an absolute path that exists (DIR given relative), DIR's CA and
  # governance, and the identity's own certificate, key and permissions.
  "$src/deploy/security/make-security" "$work/sec" gcs:gcs planner:planner-1 >/dev/null
  (cd "$work" && "$render" "$src/deploy/fastdds/loopback-udp.xml" --security sec --identity planner-1) > "$work/sec-loopback.xml"
  "$render" "$src/deploy/fastdds/lan.xml" --address 10.9.8.7 --no-shm --peer 10.9.8.1 --security "$work/sec" \
    --identity planner-1 > "$work/sec-lan.xml"
  cat > "$work/security.py" <<'PY'
import os, subprocess, sys, xml.etree.ElementTree as ET
NS = "{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}"
path, sec, identity = sys.argv[1:]
plugins = {"dds.sec.auth.plugin": "builtin.PKI-DH", "dds.sec.access.plugin": "builtin.Access-Permissions",
           "dds.sec.crypto.plugin": "builtin.AES-GCM-GMAC"}
files = {"dds.sec.auth.builtin.PKI-DH.identity_ca": "ca.pem",
         "dds.sec.auth.builtin.PKI-DH.identity_certificate": f"{identity}/cert.pem",
         "dds.sec.auth.builtin.PKI-DH.private_key": f"{identity}/key.pem",
         "dds.sec.access.builtin.Access-Permissions.permissions_ca": "ca.pem",
         "dds.sec.access.builtin.Access-Permissions.governance": "governance.p7s",
         "dds.sec.access.builtin.Access-Permissions.permissions": f"{identity}/permissions.p7s"}
participants = list(ET.parse(path).getroot().iter(NS + "participant"))
bad = [] if participants else ["no participant profile"]
for p in participants:
    name = p.get("profile_name")
    policies = p.findall(f"{NS}rtps/{NS}propertiesPolicy")
    pairs = [(e.findtext(NS + "name"), e.findtext(NS + "value"))
             for e in p.findall(f"{NS}rtps/{NS}propertiesPolicy/{NS}properties/{NS}property")]
    props = dict(pairs)
    if len(policies) != 1 or len(pairs) != len(props) or set(props) != set(plugins) | set(files):
        bad.append(f"{name}: {len(policies)} propertiesPolicy, properties {sorted(n for n, _ in pairs)}")
        continue
    bad += [f"{name}: {k} is '{props[k]}', expected '{v}'" for k, v in plugins.items() if props[k] != v]
    for key, file in files.items():
        value, want = props[key], os.path.join(sec, file)
        got = value[len("file://"):]
        if not value.startswith("file://") or not os.path.isabs(got) or not os.path.isfile(got) \
                or not os.path.samefile(got, want):
            bad.append(f"{name}: {key} is '{value}', expected file:// and the absolute path of {want}")
    cert = props["dds.sec.auth.builtin.PKI-DH.identity_certificate"][len("file://"):]
    subject = subprocess.run(["openssl", "x509", "-in", cert, "-noout", "-subject", "-nameopt", "RFC2253"],
                             capture_output=True, text=True).stdout.strip()
    if subject != f"subject=CN={identity},O=uavplan":
        bad.append(f"{name}: the certificate {cert} is '{subject}', not {identity}'s")
if bad:
    sys.exit("\n".join(f"{path}: {b}" for b in bad))
PY
  for f in sec-loopback sec-lan; do
    python3 "$work/security.py" "$work/$f.xml" "$work/sec" planner-1 || fail "--security: $f.xml"
  done
  grep -q "<address>10.9.8.7</address>" "$work/sec-lan.xml" && ! grep -q "SHM" "$work/sec-lan.xml" ||
    fail "--security lost the address or kept shared memory"
  python3 "$work/peers.py" "$work/sec-lan.xml" 10.9.8.1 || fail "--security with --peer: the peers"
  # Bad input: exit 2, a line that says what, and no half profile on stdout.
  refuses() { # MESSAGE ARG...
    local want=$1 code
    shift
    set +e
    "$render" "$@" > "$work/out" 2> "$work/err"
    code=$?
    set -e
    [ "$code" -eq 2 ] && grep -qF -- "$want" "$work/err" && [ ! -s "$work/out" ] ||
      fail "render-profile $*: exit $code, $(wc -c < "$work/out") bytes out, expected exit 2 and '$want': $(cat "$work/err")"
  }
  loopback=$src/deploy/fastdds/loopback-udp.xml
  refuses "--security and --identity go together" "$loopback" --security "$work/sec"
  refuses "--security and --identity go together" "$loopback" --identity planner-1
  refuses "--identity 'Planner_1': lower-case letters, digits and '-'" "$loopback" --security "$work/sec" --identity Planner_1
  refuses "$work/sec/planner-9/cert.pem does not exist" "$loopback" --security "$work/sec" --identity planner-9
  cp -r "$work/sec" "$work/sec-np"
  rm "$work/sec-np/planner-1/permissions.p7s"
  refuses "$work/sec-np/planner-1/permissions.p7s does not exist" "$loopback" --security "$work/sec-np" --identity planner-1
  refuses "'10.9.8' is not an IPv4 address" "$src/deploy/fastdds/lan.xml" --address 10.9.8.7 --peer 10.9.8
  refuses "'gcs.local' is not an IPv4 address" "$src/deploy/fastdds/lan.xml" --address 10.9.8.7 --peer gcs.local
  printf '%s\n' '<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles/></dds>' > "$work/none.xml"
  refuses "the profile has no <participant> to give --peer to" "$work/none.xml" --peer 10.9.8.1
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
  # Least privilege: each service mounts its own bundle and nothing else of
  # out/security, runs as a user other than root, read-only, without capabilities.
  python3 - "$work/secure.yaml" "$src" <<'PY' || fail "compose.secure.yaml is not least privilege"
import os, sys, yaml
services = yaml.safe_load(open(sys.argv[1]))["services"]
security = os.path.join(sys.argv[2], "out", "security")
bad = []
for name, s in services.items():
    user = str(s.get("user", "0")).split(":")[0]
    if user in ("0", "root") or s.get("read_only") is not True or s.get("cap_drop") != ["ALL"]:
        bad.append(f"{name}: user {user}, read_only {s.get('read_only')}, cap_drop {s.get('cap_drop')}")
    identity = s.get("environment", {}).get("UAVPLAN_IDENTITY")
    for v in s.get("volumes", []):
        source = v.split(":")[0]
        if source.startswith(security) and (identity is None or not source.startswith(os.path.join(security, identity) + os.sep)
                                            and source != os.path.join(security, identity)):
            bad.append(f"{name} ({identity}) mounts {source}")
        if source.startswith(security) and not v.endswith(":ro"):
            bad.append(f"{name}: {v} is writable")
for b in bad:
    print("  " + b, file=sys.stderr)
sys.exit(1 if bad else 0)
PY
  ;;
systemd-units)
  # Every unit, plain and with its DDS Security drop-in (deploy/systemd/security/),
  # with ExecStart pointed at the built binaries (systemd-analyze checks they exist):
  # systemd-analyze verify says nothing, netlink sockets are allowed (Fast DDS's
  # getifaddrs needs them) and the offline security exposure is OK (<= 3.9).
  bin=$3
  units=(uavplan-world-model uavplan-energy-estimator uavplan-comparator uavplan-planner@1 uavplan-discovery-server@0)
  secured=(uavplan-world-model uavplan-energy-estimator uavplan-comparator uavplan-planner@1)
  local_paths() { sed "s|/usr/local/bin/|$bin/|; s|/usr/local/lib/uavplan/|$src/deploy/systemd/|" "$@"; }
  mkdir -p "$work/plain" "$work/secure"
  for u in "$src"/deploy/systemd/*.service; do
    local_paths "$u" > "$work/plain/$(basename "$u")"
    local_paths "$u" > "$work/secure/$(basename "$u")"
  done
  for d in "$src"/deploy/systemd/security/*.service.d; do
    mkdir -p "$work/secure/$(basename "$d")"
    local_paths "$d/dds-security.conf" > "$work/secure/$(basename "$d")/dds-security.conf"
  done
  for dir in plain secure; do
    cp "$work/$dir/uavplan-planner@.service" "$work/$dir/uavplan-planner@1.service"
    cp "$work/$dir/uavplan-discovery-server@.service" "$work/$dir/uavplan-discovery-server@0.service"
  done
  check_unit() { # DIR UNIT
    local f="$work/$1/$2.service" what="$2 ($1)" level
    systemd-analyze verify --man=no "$f" > "$work/verify.log" 2>&1 || fail "$what: $(cat "$work/verify.log")"
    [ ! -s "$work/verify.log" ] || fail "$what: systemd-analyze says: $(cat "$work/verify.log")"
    systemd-analyze security --offline=true "$f" > "$work/security.log" 2>&1 || true
    grep -q "RestrictAddressFamilies=~AF_NETLINK .*may allocate netlink sockets" "$work/security.log" ||
      fail "$what: netlink sockets are not allowed (RestrictAddressFamilies= needs AF_NETLINK for getifaddrs)"
    level=$(sed -n "s/.*Overall exposure level for $2.service: \([0-9.]*\) .*/\1/p" "$work/security.log")
    [ -n "$level" ] || fail "$what: no exposure level in: $(tail -3 "$work/security.log")"
    awk -v l="$level" 'BEGIN { exit !(l <= 3.9) }' || fail "$what: exposure $level, above 3.9 (OK): $(grep "✗" "$work/security.log")"
    echo "  $what: exposure $level, netlink allowed"
  }
  for u in "${units[@]}"; do check_unit plain "$u"; done
  for u in "${secured[@]}"; do
    check_unit secure "$u"
    # The drop-in's command is the unit's, with the profile it renders.
    base=${u%@*}; [ "$base" = "$u" ] || base="$base@"
    a=$(grep "^ExecStart=/" "$src/deploy/systemd/$base.service" | sed 's|--profile [^ ]*||')
    b=$(grep "^ExecStart=/" "$src/deploy/systemd/security/$base.service.d/dds-security.conf" | sed 's|--profile [^ ]*||')
    [ "$a" = "$b" ] || fail "$u: the secured ExecStart differs from the unit's: '$b' vs '$a'"
    grep -q "^ExecStartPre=/usr/local/lib/uavplan/secure-profile %t/" "$src/deploy/systemd/security/$base.service.d/dds-security.conf" ||
      fail "$u: no secure-profile"
    for f in cert.pem key.pem permissions.p7s ca.pem governance.p7s; do
      grep -q "^LoadCredential=$f:/etc/uavplan/security/[a-z0-9-]*/$f$" "$src/deploy/systemd/security/$base.service.d/dds-security.conf" ||
        fail "$u: no LoadCredential= of $f"
    done
  done
  grep -q "^UAVPLAN_DOMAIN=" "$src/deploy/systemd/uavplan.env" || fail "no domain in uavplan.env"

  # secure-profile as the ExecStartPre runs it: one identity's bundle as the
  # credentials directory, the host's rendered profile in UAVPLAN_PROFILE; then
  # a secured participant starts with it (uavplan's own checks of the files
  # pass, through the links), on loopback.
  "$src/deploy/security/make-security" "$work/sec" gcs:gcs >/dev/null
  mkdir -p "$work/creds"
  cp "$work/sec/gcs"/{cert.pem,key.pem,permissions.p7s,ca.pem,governance.p7s} "$work/creds/"
  [ "$(ls "$work/sec/gcs" | tr '\n' ' ')" = "ca.pem cert.pem governance.p7s key.pem permissions.p7s " ] ||
    fail "the gcs bundle: $(ls "$work/sec/gcs")"
  for host in lan loopback-udp; do
    [ $host = lan ] && address=(--address 10.9.8.7) || address=()
    "$render" "$src/deploy/fastdds/$host.xml" "${address[@]}" > "$work/$host.xml"
    CREDENTIALS_DIRECTORY=$work/creds UAVPLAN_PROFILE=$work/$host.xml "$src/deploy/systemd/secure-profile" "$work/run-$host" ||
      fail "secure-profile failed"
    grep -q "file://$work/run-$host/security/identity/key.pem" "$work/run-$host/profile.xml" || fail "secure-profile: no private key"
  done
  grep -q "<address>10.9.8.7</address>" "$work/run-lan/profile.xml" || fail "secure-profile lost the host's address"
  [ "$(readlink -f "$work/run-lan/security/identity/key.pem")" = "$work/creds/key.pem" ] ||
    fail "secure-profile: the key is not the credential"
  timeout 30 "$bin/uavplan" status --listen 0.3 --domain $((100 + $$ % 100)) --profile "$work/run-loopback-udp/profile.xml" \
    > "$work/status.log" 2>&1 || fail "a participant with the secure-profile profile: $(cat "$work/status.log")"
  set +e
  rm "$work/creds/key.pem"
  CREDENTIALS_DIRECTORY=$work/creds UAVPLAN_PROFILE=$work/lan.xml "$src/deploy/systemd/secure-profile" "$work/run2" 2>"$work/err"
  a=$?
  set -e
  [ "$a" -eq 2 ] && grep -q "key.pem does not exist" "$work/err" || fail "a missing credential: exit $a, $(cat "$work/err")"
  ;;
*) fail "unknown case $case" ;;
esac
echo "ok: $case"
