#!/usr/bin/env bash
# What an operator reads: the top view's labels, the speed advice, report.html
# rendered in headless Chromium, a plot that fails said.
# Usage: report_test.sh UAVPLAN EXAMPLES DATA CASE
set -euo pipefail
uavplan=$1 examples=$2 data=$3 case=$4
. "$(dirname "$0")/cli_work_lib.sh"

case $case in
top-view-labels)
  # Issue 31: the top view's labels overlapped ("4 2 3", the wind over the north arrow) and the trees had
  # no names. Read back from the SVG: every tree named by its id, and no two texts in the field overlap
  # (boxes from the font size, 0.62 em a character, as DejaVu Sans sets digits and lower case).
  cp "$examples/orchard.yaml" "$work/w.yaml"
  printf 'wind: {speed_mps: 4.5, from_deg: 225}\n' >> "$work/w.yaml"
  expect_exit 0 "$uavplan" plan "$work/w.yaml" --out "$work/o"
  python3 - "$work/o/top-view.svg" <<'PY'
import re, sys
svg = open(sys.argv[1]).read()
texts = []
for m in re.finditer(r'<g transform="translate\(([-\d.]+),([-\d.]+)\)"[^>]*font-size="([\d.]+)"[^>]*>\s*<text>(.*?)</text>', svg, re.S):
    x, y, size, body = float(m[1]), float(m[2]), float(m[3]), re.sub(r"<[^>]+>", "", m[4]).strip()
    if body:
        texts.append((x, y, size, body))
names = {t[3] for t in texts}
for i in range(1, 30):
    assert f"tree-{i:02d}" in names, f"tree-{i:02d} not named"
assert "4.5 m/s from 225 deg" in names and "N" in names, sorted(names)
# The field and the strip below it: the labels uavplan places (tick labels and the key are gnuplot's).
field = [t for t in texts if re.fullmatch(r"tree-\d\d|start|goal|\d+|\d+, goal|\d+-\d+|N|.* m/s from .* deg", t[3])]
boxes = [(x, y, 0.31 * size * len(body), 0.5 * size, body) for x, y, size, body in field]
for i, a in enumerate(boxes):
    for b in boxes[i + 1:]:
        assert not (abs(a[0] - b[0]) < a[2] + b[2] and abs(a[1] - b[1]) < a[3] + b[3]), f"'{a[4]}' overlaps '{b[4]}'"
print(f"{len(field)} labels, none overlapping")
PY
  ;;
speed-hint-stops-within-the-margin)
  # Issue 31: "at 12.5 m/s this path would use 58 % less energy" was advised for a path 2 m above ground
  # that passes 1.2 m from trees. A speed is advised only if the vehicle stops from it within the margin
  # the path keeps (WPNAV_ACCEL 2.5 m/s^2: v <= sqrt(2 a d)); in an open field the best speed stands.
  sed 's/^  safety_radius_m: 0.5/  safety_radius_m: 0.5\n  autopilot: trapezoid/' "$examples/orchard.yaml" > "$work/trees.yaml"
  python3 - "$work/trees.yaml" "$work/open.yaml" <<'PY'
import re, sys
s = open(sys.argv[1]).read()
open(sys.argv[2], "w").write(re.sub(r"obstacles:\n(\s+- \{.*\}\n)+", "obstacles: []\n", s))
PY
  for m in trees open; do
    expect_exit 0 "$uavplan" plan "$work/$m.yaml" --out "$work/$m"
    python3 - "$work/out" "$work/$m/result.json" "$m" <<'PY'
import json, math, re, sys
out, r, kind = open(sys.argv[1]).read(), json.load(open(sys.argv[2])), sys.argv[3]
line = re.search(r"^speed +flown at [\d.]+ m/s; at ([\d.]+) m/s", out, re.M)
if kind == "open":
    assert line and float(line[1]) > 10, f"no best speed in an open field: {out}"
else:
    stop = math.sqrt(2 * 2.5 * r["min_clearance_m"])
    assert not line or float(line[1]) <= stop, f"advised {line[1]} m/s; it stops within {r['min_clearance_m']:.2f} m only below {stop:.1f}"
print(kind, line[0] if line else "no speed advised")
PY
  done
  ;;
report-renders)
  # report.html: self-contained (no script, no external resource), and headless Chromium renders it.
  expect_exit 0 "$uavplan" plan "$examples/orchard.yaml" --out "$work/o"
  r="$work/o/report.html"
  grep -q "FLYABLE: every flight check passed" "$r" || fail "no verdict"
  for p in "<script" "src=\"http" "href=\"http" "url(http" "src=\"/"; do ! grep -q "$p" "$r" || fail "report.html has '$p'"; done
  [ "$(grep -c "<svg" "$r")" -ge 3 ] || fail "plots not inlined"
  # A newcomer's reads (issue 31): the waypoint table's times are the flight's (they summed 4c's trapezoid:
  # 20.8 s against 22.4 s), mission.param says how to load it, and the terminal says how many waypoints fly.
  python3 - "$r" "$work/o/result.json" "$work/out" <<'PY'
import json, re, sys
page, r, out = open(sys.argv[1]).read(), json.load(open(sys.argv[2])), open(sys.argv[3]).read()
goal = re.search(r"<td>goal</td>(?:<td[^>]*>[^<]*</td>)*?<td class=\"num\">([\d.]+)</td></tr>", page)
assert goal and abs(float(goal[1]) - r["flight_time_s"]) < 0.06, (goal and goal[1], r["flight_time_s"])
assert re.search(r"mission\.param</a></td><td>load on the vehicle BEFORE the mission", page), "mission.param: no use"
n = len(r["waypoints_enu"]) - 2
assert re.search(rf"10 waypoints searched, {n} flown" if n < 10 else r"10 waypoints,", out), out[:400]
PY
  # In a network namespace of its own: the browser can reach nothing, whatever it would try.
  timeout 120 unshare --net -- chromium --headless=new --no-sandbox --disable-gpu --no-first-run --disable-extensions \
    --disable-background-networking --disable-component-update --disable-sync --disable-default-apps \
    --user-data-dir="$work/chrome" --window-size=1100,2400 --screenshot="$work/report.png" "file://$r" >/dev/null 2>&1 ||
    fail "chromium failed"
  python3 - "$work/report.png" <<'PY'
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
w, h = struct.unpack(">II", data[16:24])
assert (w, h) == (1100, 2400), (w, h)
# Inflate the image and count distinct bytes per row: a blank page has one colour.
pos, idat = 8, b""
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    if kind == b"IDAT":
        idat += data[pos + 8:pos + 8 + n]
    pos += 12 + n
raw = zlib.decompress(idat)
assert len(set(raw[: len(raw) // 3])) > 50, "the screenshot is (nearly) blank"
print(f"report.png {w}x{h}, {len(data)} bytes")
PY
  # Each section laid out by the browser: a page beside it (a script of the test's, never the report's)
  # measures the rendered report in a frame; --dump-dom prints what it found.
  cat > "$work/o/probe.html" <<'HTML'
<html><body><iframe id="f" src="report.html" style="width:1100px;height:2400px"></iframe><pre id="out">none</pre>
<script>
document.getElementById('f').onload = () => {
  const d = document.getElementById('f').contentDocument;
  const box = e => { const b = e.getBoundingClientRect(); return [Math.round(b.width), Math.round(b.height)]; };
  document.getElementById('out').textContent = JSON.stringify({
    sections: [...d.querySelectorAll('h2')].map(h => [h.textContent, box(h)]),
    plots: [...d.querySelectorAll('svg')].map(box), tables: [...d.querySelectorAll('table')].map(box)});
};
</script></body></html>
HTML
  timeout 120 unshare --net -- chromium --headless=new --no-sandbox --disable-gpu --no-first-run --disable-extensions \
    --disable-background-networking --disable-component-update --disable-sync --disable-default-apps \
    --allow-file-access-from-files --virtual-time-budget=5000 --user-data-dir="$work/chrome2" \
    --dump-dom "file://$work/o/probe.html" > "$work/dom.html" 2>/dev/null || fail "chromium --dump-dom failed"
  rm -f "$work/o/probe.html"
  python3 - "$work/dom.html" <<'PY'
import html, json, re, sys
found = re.search(r'<pre id="out">([^<]*)</pre>', open(sys.argv[1]).read())
assert found and found[1] != "none", "the probe saw no report"
r = json.loads(html.unescape(found[1]))
names = [s[0] for s in r["sections"]]
for want in ("What was planned", "Result", "Flight checks", "Waypoints", "Plots", "Files", "Sign-off"):
    assert want in names, f"no section '{want}': {names}"
for name, (w, h) in r["sections"]:
    assert w > 300 and h > 10, f"section '{name}' not laid out: {w}x{h}"
assert len(r["plots"]) >= 3 and all(w >= 400 and h >= 200 for w, h in r["plots"]), f"plots: {r['plots']}"
assert len(r["tables"]) >= 4 and all(w > 100 and h > 40 for w, h in r["tables"]), f"tables: {r['tables']}"
print(f"{len(names)} sections, {len(r['plots'])} plots, {len(r['tables'])} tables laid out")
PY
  ;;
plot-failure-is-said)
  # No gnuplot on PATH: every other file is written, and the summary, stderr
  # and report.html say which plot is missing and why; exit 4.
  expect_exit 4 env PATH=/nonexistent "$uavplan" plan "$examples/orchard.yaml" --iterations 20 --out "$work/o"
  for f in result.json mission.waypoints mission.plan mission.kml report.html; do [ -s "$work/o/$f" ] || fail "no $f"; done
  [ ! -e "$work/o/top-view.png" ] || fail "a plot file was left"
  grep -q "^PLOT FAILED top-view: cannot run gnuplot" "$work/out" || fail "summary: $(cat "$work/out")"
  grep -q "no plot altitude: cannot run gnuplot" "$work/err" || fail "stderr: $(cat "$work/err")"
  grep -q "No power plot: cannot run gnuplot" "$work/o/report.html" || fail "report.html does not say why"
  # --json says it too.
  expect_exit 4 env PATH=/nonexistent "$uavplan" plan "$examples/orchard.yaml" --iterations 20 --out "$work/o" --json
  [ "$(json "$work/out" "[f['plot'] for f in d['plots_failed']] == ['top-view', 'altitude', 'power'] and d['exit_code'] == 4")" = True ] ||
    fail "--json: $(head -c 400 "$work/out")"
  ;;
*) fail "unknown case $case" ;;
esac
echo "ok: $case"
