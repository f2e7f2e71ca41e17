#!/usr/bin/env bash
# Runs the README's commands as a user types them: verbatim, with relative
# paths, from a fresh working directory that is not the repository (build/bin
# and examples/ reached through it as the README writes them). Usage:
#   readme_test.sh README BIN_DIR EXAMPLES local|dds
# local: the block after "<!-- readme-test: local -->"; dds: the block after
# "<!-- readme-test: dds -->", on a random domain instead of 42 (each test its
# own domain) and on the loopback profile the commands default to.
set -euo pipefail
readme=$1 bin=$2 examples=$3 case=$4
work=$(mktemp -d)
launched=""
cleanup() {
  if [ -n "$launched" ]; then kill -TERM "$launched" 2>/dev/null || true; wait "$launched" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# The fenced block after the marker, as it is in the README.
block() {
  awk -v marker="<!-- readme-test: $1 -->" '
    $0 == marker { armed = 1; next }
    armed && /^```/ { if (inside) exit; inside = 1; next }
    inside { print }' "$readme"
}
mkdir -p "$work/build" "$work/user"
ln -s "$bin" "$work/build/bin"
cp -r "$examples" "$work/examples"
cd "$work"
script=$(block "$case")
[ -n "$script" ] || fail "no block marked readme-test: $case in $readme"

case $case in
local)
  printf '%s\n' "$script" > "$work/commands.sh"
  bash -euo pipefail "$work/commands.sh" > "$work/stdout" 2> "$work/stderr" ||
    fail "a README command failed: $(tail -5 "$work/stderr")"
  ! grep -q "PLOT FAILED\|no plot" "$work/stdout" "$work/stderr" || fail "a plot failed: $(grep -h "plot" "$work/stderr")"
  for d in out out/paper out/optimum; do
    for f in result.json report.html mission.waypoints mission.plan top-view.png top-view.svg altitude.svg power.svg; do
      [ -s "$d/$f" ] || fail "$d/$f is missing"
    done
  done
  for f in table.md runs.csv convergence.png top-view.png altitude.png power.png; do
    [ -s "out/bench/$f" ] || fail "out/bench/$f is missing"
  done
  grep -q '^| preset default |' out/bench/table.md || fail "bench printed no table"
  python3 -c "import json; d = json.load(open('out/world.json')); assert len(d['obstacles']) == 29" || fail "world.json"
  # The report has its plots inline, none missing, and the relative --out it was given.
  [ "$(grep -c '<svg' out/report.html)" -ge 3 ] && ! grep -q "No top-view plot\|No altitude plot\|No power plot" out/report.html ||
    fail "report.html lacks a plot"
  grep -q "uavplan plan examples/orchard.yaml --out out" out/report.html || fail "report.html does not give the command"
  ;;
dds)
  domain=$((RANDOM % 200 + 20))
  script=${script//--domain 42/--domain $domain}
  # The first line starts the system in the background: run it so that the
  # test can stop it, then the rest in order.
  first=$(printf '%s\n' "$script" | head -1)
  [[ $first == *"launch"*"&"* ]] || fail "the dds block does not start with launch ... &"
  mkdir -p out
  bash -c "${first%&*}" > "$work/launch.out" 2>&1 &
  launched=$!
  printf '%s\n' "$script" | tail -n +2 > "$work/commands.sh"
  bash -euo pipefail "$work/commands.sh" > "$work/stdout" 2> "$work/stderr" ||
    fail "a README command failed: $(tail -5 "$work/stderr") (launch: $(tail -5 "$work/launch.out"))"
  [ -s out/dds/mission.waypoints ] && [ -s out/dds/report.html ] || fail "out/dds is incomplete"
  python3 - <<'PY' || fail "the pool's default planner was not used"
import json
d = json.load(open("out/pool/result.json"))
assert d["algorithm"] == "tlbo", (d["preset"], d["algorithm"])
PY
  grep -q "served by" "$work/stdout" || fail "no 'served by' line"
  ;;
*) fail "unknown case $case" ;;
esac
echo "ok: readme $case"
