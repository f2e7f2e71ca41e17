#!/usr/bin/env bash
# Field data as it is, vehicle files as they will be flown, outputs that
# stay one set (issue 28): fixtures like the cases of the third hostile
# pass, made with the tools GIS users and GCSs use (GDAL's, Python's).
# Usage: field_files_test.sh UAVPLAN EXAMPLES CASE
set -euo pipefail
uavplan=$1 examples=$2 case=$3
. "$(dirname "$0")/cli_lib.sh"
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }
geodata() { cp "$examples/orchard-geodata.yaml" "$examples/orchard-trees.kml" "$examples/orchard-dem.tif" .; }

case $case in
dem-units-and-scales)
  # The orchard's DEM in feet, and as Int16 decimetres with scale 0.1: the
  # same ground under every tree (issue 28: 12.7 m and 75 m underground).
  geodata
  "$uavplan" world orchard-geodata.yaml > metres.json
  gdal_translate -q -scale 0 100 0 328.0839895 orchard-dem.tif feet.tif
  gdal_edit.py -units ft feet.tif
  gdal_translate -q -ot Int16 -scale 0 100 0 1000 orchard-dem.tif dm.tif
  gdal_edit.py -scale 0.1 -offset 0 dm.tif
  gdal_translate -q -scale 0 100 0 100 orchard-dem.tif furlong.tif
  gdal_edit.py -units furlong furlong.tif
  for f in feet dm; do
    sed "s/dem: orchard-dem.tif/dem: $f.tif/" orchard-geodata.yaml > $f.yaml
    "$uavplan" world $f.yaml > $f.json
    python3 - metres.json $f.json <<'PY'
import json, sys
a, b = (json.load(open(f))["obstacles"] for f in sys.argv[1:])
worst = max(abs(x["base_z"] - y["base_z"]) for x, y in zip(a, b))
assert worst < 0.06, f"{sys.argv[2]}: the ground differs by {worst:.3f} m from the metre DEM's"
PY
  done
  sed "s/dem: orchard-dem.tif/dem: furlong.tif/" orchard-geodata.yaml > furlong.yaml
  expect_exit 2 "$uavplan" world furlong.yaml
  grep -q "furlong.tif: its elevations are in 'furlong'" err || fail "an unknown unit: $(cat err)"
  # 24 m pixels over the field (77 x 51 m; UTM x 294891-294969, y
  # 1353045-1353096): 4 x 3 of them cover it, though uavplan's resampling
  # grid (24 m cells from the corner: 96 x 72 m) reaches past their edge.
  gdalwarp -q -tr 24 24 -te 294880 1353032 294976 1353104 -r bilinear orchard-dem.tif coarse.tif
  sed "s/dem: orchard-dem.tif/dem: coarse.tif/" orchard-geodata.yaml > coarse.yaml
  expect_exit 0 "$uavplan" world coarse.yaml
  ;;
multipart-and-buildings)
  # The orchard's trees as one MultiPoint (a GIS export of a layer as one
  # feature), as a KML MultiGeometry, and a barn as a polygon across the
  # straight line between start and goal.
  geodata
  python3 - "$examples/orchard-trees.kml" <<'PY'
import json, math, re, sys
kml = open(sys.argv[1]).read()
trees = [(float(x), float(y)) for x, y in re.findall(r"<coordinates>([-\d.]+),([-\d.]+),0</coordinates>", kml)]
json.dump({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"id": "orchard", "radius_m": 1.9},
           "geometry": {"type": "MultiPoint", "coordinates": [list(t) for t in trees]}}]}, open("multi.geojson", "w"))
points = "".join(f"<Point><coordinates>{x},{y},0</coordinates></Point>" for x, y in trees)
open("multi.kml", "w").write('<?xml version="1.0" encoding="UTF-8"?><kml xmlns="http://www.opengis.net/kml/2.2"><Document>'
                             f"<Placemark><name>orchard</name><MultiGeometry>{points}</MultiGeometry></Placemark>"
                             "</Document></kml>\n")
# The barn: 8 m x 6 m, its middle on the line from start to goal, 33 m along.
lat0, lon0 = 12.233106, 109.114506
def ll(x, y):
    return [lon0 + x / (111320 * math.cos(math.radians(lat0))), lat0 + y / 110574]
ring = [ll(x, y) for x, y in ((36, 18.5), (44, 18.5), (44, 24.5), (36, 24.5), (36, 18.5))]
json.dump({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"id": "barn", "height_m": 5},
           "geometry": {"type": "Polygon", "coordinates": [ring]}}]}, open("barn.geojson", "w"))
PY
  for f in multi.geojson multi.kml; do
    sed "s/file: orchard-trees.kml/file: $f/" orchard-geodata.yaml > m.yaml
    "$uavplan" world m.yaml > w.json
    [ "$(json w.json "len(d['obstacles'])")" = 29 ] || fail "$f: $(json w.json "len(d['obstacles'])") trees, expected 29"
  done
  # A list of sources: the trees and the barn.
  python3 - <<'PY'
text = open("orchard-geodata.yaml").read()
text = text.replace("obstacles_from:\n  file: orchard-trees.kml", "obstacles_from:\n- file: orchard-trees.kml")
text = text.replace("  radius_m: 1.5 ", "  radius_m: 1.5\n  height_m: 6.0\n- file: barn.geojson #").replace("  height_m: 6.0\nvehicle", "vehicle")
open("barn.yaml", "w").write(text)
PY
  grep -q "barn.geojson" barn.yaml || fail "the barn mission was not written"
  expect_exit 0 "$uavplan" plan barn.yaml --iterations 30 --islands 1 --out o
  python3 - o/result.json barn.geojson o/mission.plan <<'PY'
import json, math, sys
r = json.load(open(sys.argv[1]))
ring = json.load(open(sys.argv[2]))["features"][0]["geometry"]["coordinates"][0]
lat0, lon0 = 12.233106, 109.114506
xy = [((lon - lon0) * 111320 * math.cos(math.radians(lat0)), (lat - lat0) * 110574) for lon, lat in ring]
x0, x1 = min(p[0] for p in xy), max(p[0] for p in xy)
y0, y1 = min(p[1] for p in xy), max(p[1] for p in xy)
w = r["waypoints_geodetic"]  # [lat, lon, alt]
pts = [((p[1] - lon0) * 111320 * math.cos(math.radians(lat0)), (p[0] - lat0) * 110574) for p in w]
inside = 0
for (ax, ay), (bx, by) in zip(pts, pts[1:]):
    for k in range(201):
        x, y = ax + (bx - ax) * k / 200, ay + (by - ay) * k / 200
        inside += x0 - 0.45 < x < x1 + 0.45 and y0 - 0.45 < y < y1 + 0.45
assert inside == 0, f"{inside} path samples within the barn's safety margin"
polygons = json.load(open(sys.argv[3]))["geoFence"]["polygons"]
assert [p["inclusion"] for p in polygons] == [True, False], "the barn is no exclusion polygon of the .plan"
PY
  [ -s o/mission-buildings.geojson ] || fail "no mission-buildings.geojson"
  grep -q "<name>buildings</name>" o/mission.kml || fail "no buildings folder in the KML"
  # A line is no obstacle: refused by name.
  printf '{"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [[109.1146, 12.2332], [109.1150, 12.2334]]}}\n' > hedge.geojson
  sed "s/file: orchard-trees.kml/file: hedge.geojson/" orchard-geodata.yaml > hedge.yaml
  expect_exit 2 "$uavplan" world hedge.yaml
  grep -q "is a line; give trees as points and buildings or hedges as polygons" err || fail "a line: $(cat err)"
  ;;
geopackage-and-text-as-written)
  geodata
  # A GeoPackage QGIS saved its style into (a layer_styles table beside the layer).
  ogr2ogr -q -f GPKG trees.gpkg orchard-trees.kml
  python3 - trees.gpkg <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
db.execute("CREATE TABLE layer_styles (id INTEGER PRIMARY KEY, f_table_name TEXT, styleQML TEXT, styleSLD TEXT)")
db.execute("INSERT INTO layer_styles VALUES (1, 'orchard_trees', '<qgis/>', '')")
db.execute("INSERT INTO gpkg_contents (table_name, data_type, identifier) VALUES ('layer_styles', 'attributes', 'layer_styles')")
db.commit()
PY
  sed "s/file: orchard-trees.kml/file: trees.gpkg/" orchard-geodata.yaml > gpkg.yaml
  expect_exit 0 "$uavplan" world gpkg.yaml
  [ "$(json out "len(d['obstacles'])")" = 29 ] || fail "the GeoPackage's trees"
  # A right-to-left override in a tree's name reaches no terminal raw.
  # (Its radius 0, so that the error names it.)
  sed 's|<name>tree-01</name><ExtendedData><Data name="radius_m"><value>1.4|<name>tree-\xe2\x80\xae10-eert</name><ExtendedData><Data name="radius_m"><value>0|' \
    orchard-trees.kml > bidi.kml
  sed "s/file: orchard-trees.kml/file: bidi.kml/" orchard-geodata.yaml > bidi.yaml
  expect_exit 2 "$uavplan" world bidi.yaml
  ! grep -q $'\xe2\x80\xae' err out || fail "a raw U+202E reached the terminal"
  grep -q 'u202e' err || fail "the override is not shown escaped: $(cat err)"
  # Byte-order marks, as Excel and Notepad write them: a .plan, a CSV path, a grid.
  expect_exit 0 "$uavplan" plan "$examples/orchard.yaml" --iterations 20 --islands 1 --out p
  { printf '\xef\xbb\xbf'; cat p/mission.plan; } > bom.plan
  { printf '\xef\xbb\xbfx,y,z\n'; json p/result.json "'\n'.join(','.join(map(str, w)) for w in d['waypoints_enu'])"; } > bom.csv
  for f in bom.plan bom.csv; do expect_exit 0 "$uavplan" evaluate "$examples/orchard.yaml" $f; done
  { printf '\xef\xbb\xbf'; cat "$examples/terrain-hill.asc"; } > terrain-hill.asc
  cp "$examples/terrain-hill.yaml" .
  expect_exit 0 "$uavplan" world terrain-hill.yaml
  ;;
evaluate-reads-what-arducopter-flies)
  # A file of many waypoints to edit (needless ones kept, no route offered: this is about what evaluate reads).
  expect_exit 0 "$uavplan" plan "$examples/orchard.yaml" --iterations 30 --islands 1 --param prune_waypoints=0 --param route_candidates=0 --out p
  python3 - p/mission.waypoints <<'PY'
import sys
rows = [r.split("\t") for r in open(sys.argv[1]).read().splitlines()[1:]]
def save(name, rs):
    for i, r in enumerate(rs):
        r[0] = str(i)
    open(name, "w").write("QGC WPL 110\n" + "\n".join("\t".join(r) for r in rs) + "\n")
def copy():
    return [list(r) for r in rows]
waypoints = [i for i, r in enumerate(rows) if r[3] == "16" and i > 0]
rs = copy(); rs[waypoints[2]][3] = "82"; rs[waypoints[2]][8:10] = ["12.2333247", "109.1147211"]; save("spline.waypoints", rs)
rs = copy(); rs[-1][8:10] = ["12.2333247", "109.1147211"]; save("land-on-tree.waypoints", rs)  # tree-09
rs = copy(); rs[waypoints[1]][8:10] = ["12.2333247", "109.1147211"]; save("wp-on-tree.waypoints", rs)
rs = copy(); rs.insert(len(rs) - 1, ["0", "0", "0", "177", str(waypoints[0]), "60", "0", "0", "0", "0", "0", "1"]); save("jump.waypoints", rs)
rs = copy(); rs[waypoints[3]][4] = "3600"; save("hold.waypoints", rs)
rs = copy(); rs.insert(waypoints[4], ["0", "0", "3", "20"] + ["0"] * 7 + ["1"]); save("rtl.waypoints", rs)
rs = copy(); rs[1][8:10] = ["0", "0"]; save("takeoff.waypoints", rs)
rs = copy(); rs[0][8] = "%.8f" % (float(rs[0][8]) + 0.00003); save("home-moved.waypoints", rs)  # Mission Planner's GPS home
rs = copy(); rs[0][10] = "%.2f" % (float(rs[0][10]) + 34.2); save("home-gps-alt.waypoints", rs)  # its GPS altitude
rs = copy(); rs[1][10] = "3.0000"; save("takeoff-3m.waypoints", rs)  # TAKEOFF raised by hand, still in the band
rs = copy(); rs[1][10] = "9.0000"; save("takeoff-9m.waypoints", rs)  # above the band's 4 m
rs = copy()
for c in ("201", "206", "183", "115", "2000"):  # ROI, camera, servo, yaw, capture: they move nothing
    rs.insert(waypoints[1], ["0", "0", "3", c, "1", "1", "0", "0", "12.2333", "109.1148", "0", "1"])
save("camera.waypoints", rs)
PY
  expect_exit 2 "$uavplan" evaluate "$examples/orchard.yaml" spline.waypoints
  grep -q "spline.waypoints: line [0-9]*, item [0-9]* (NAV_SPLINE_WAYPOINT)" err || fail "spline: $(cat err)"
  expect_exit 2 "$uavplan" evaluate "$examples/orchard.yaml" land-on-tree.waypoints
  grep -q "from the mission's goal .* (the flight ends at line" err || fail "LAND moved: $(cat err)"
  # A finding names the file's rows, as Mission Planner numbers them (it named W-numbers alone).
  expect_exit 3 "$uavplan" evaluate "$examples/orchard.yaml" wp-on-tree.waypoints
  grep -q "not flyable: collision_free: tree 'tree-09': .* (line [0-9]*, item [0-9]*, NAV_[A-Z]* -> line [0-9]*, item [0-9]*, NAV_[A-Z]*)" err ||
    fail "the rows are not named: $(cat err)"
  # ArduCopter takes off where it is armed, to the file's TAKEOFF altitude:
  # a home or TAKEOFF edited by hand is scored from there, and said (it was
  # refused, exit 2, with no score).
  expect_exit 0 "$uavplan" evaluate "$examples/orchard.yaml" home-moved.waypoints
  [ "$(json out "any('3.32 m from the mission' in w and 'scored from where it takes off' in w for w in d['warnings'])")" = True ] ||
    fail "home moved: $(cat out err)"
  expect_exit 0 "$uavplan" evaluate "$examples/orchard.yaml" takeoff-3m.waypoints
  [ "$(json out "d['flyable'] and 'takes off to (lat 12.233194, lon 109.114557, 3 m above' in d['warnings'][0]")" = True ] ||
    fail "TAKEOFF at 3 m: $(cat out err)"
  expect_exit 3 "$uavplan" evaluate "$examples/orchard.yaml" takeoff-9m.waypoints
  grep -q "not flyable: within_band" err || fail "TAKEOFF above the band: $(cat err)"
  # Home's altitude in the file moves nothing: ArduCopter measures from where it is armed.
  expect_exit 0 "$uavplan" evaluate "$examples/orchard.yaml" home-gps-alt.waypoints
  [ "$(json out "d['flyable'] and any(\"home's altitude in the file\" in w for w in d['warnings'])")" = True ] ||
    fail "home's altitude: $(cat out err)"
  expect_exit 3 "$uavplan" evaluate "$examples/orchard.yaml" jump.waypoints
  [ "$(json out "d['flown_points'] > 600 and d['flight_time_s'] > 60 * 20")" = True ] || fail "DO_JUMP not flown 60 times"
  expect_exit 3 "$uavplan" evaluate "$examples/orchard.yaml" hold.waypoints
  [ "$(json out "d['flight_time_s'] > 3600 and not d['within_battery']")" = True ] || fail "the hold is not scored"
  expect_exit 2 "$uavplan" evaluate "$examples/orchard.yaml" rtl.waypoints
  grep -q "the vehicle returns to launch and lands at line" err || fail "RTL mid-mission: $(cat err)"
  expect_exit 0 "$uavplan" evaluate "$examples/orchard.yaml" takeoff.waypoints
  expect_exit 0 "$uavplan" evaluate "$examples/orchard.yaml" camera.waypoints
  [ "$(json out "d['flyable']")" = True ] || fail "camera items changed the verdict"
  ;;
outputs-stay-one-set)
  o="$examples/orchard.yaml"
  # A run waits for the folder's lock: nothing of it lands while another
  # run's files move (issue 28: two runs left a mixed set).
  mkdir -p lock && : > lock/.uavplan-lock
  flock lock/.uavplan-lock -c 'sleep 2; touch lock/released' &
  holder=$!
  sleep 0.3
  expect_exit 0 "$uavplan" plan "$o" --iterations 5 --islands 1 --out lock
  [ -e lock/released ] || fail "the plan committed its files while the lock was held"
  wait "$holder"
  # --out . beside a tree survey named mission.kml: refused, the survey kept.
  mkdir survey && cp "$examples/orchard-dem.tif" survey/ && cp "$examples/orchard-trees.kml" survey/mission.kml
  sed "s/file: orchard-trees.kml/file: mission.kml/" "$examples/orchard-geodata.yaml" > survey/m.yaml
  (cd survey && expect_exit 2 "$uavplan" plan m.yaml --iterations 5 --islands 1 --out .)
  cmp survey/mission.kml "$examples/orchard-trees.kml" || fail "the survey named mission.kml was replaced"
  grep -q "mission.kml there is an input of this run" survey/err || fail "not said: $(cat survey/err)"
  # A no-route exit after a flyable plan: no vehicle file or result of the
  # earlier plan is left beside it (set aside, not lost).
  expect_exit 0 "$uavplan" plan "$o" --iterations 5 --islands 1 --out n
  python3 - "$o" wall.yaml <<'PY'
import re, sys
text = open(sys.argv[1]).read()
wall = "".join(f"  - {{id: wall-{k}, lat: {12.233106 + k * 0.0000181:.7f}, lon: 109.114870, radius_m: 1.2, height_m: 9.0}}\n"
               for k in range(27))
open(sys.argv[2], "w").write(re.sub(r"obstacles:\n(  - .*\n)+", "obstacles:\n" + wall, text))
PY
  expect_exit 3 "$uavplan" plan wall.yaml --out n
  grep -q "no route exists" err || fail "the wall mission has a route: $(cat err)"
  for f in mission.waypoints mission.plan result.json; do [ ! -e "n/$f" ] || fail "n/$f of the earlier plan is left"; done
  [ -s n/.uavplan-retired/mission.waypoints ] || fail "the earlier plan's files were not set aside"
  # A user's ~/.gnuplot changes nothing (it removed every tree).
  expect_exit 0 "$uavplan" plan "$o" --iterations 5 --islands 1 --out plain
  mkdir home && echo 'set datafile separator ","' > home/.gnuplot
  HOME=$work/home GNUPLOT_LIB=$work/home expect_exit 0 "$uavplan" plan "$o" --iterations 5 --islands 1 --out styled
  cmp plain/top-view.svg styled/top-view.svg || fail "~/.gnuplot changed the top view"
  # A report.html of the user's in --out: refused, kept.
  mkdir mine && echo mine > mine/report.html
  expect_exit 2 "$uavplan" plan "$o" --iterations 5 --islands 1 --out mine
  [ "$(cat mine/report.html)" = mine ] || fail "the user's report.html was replaced"
  ;;
numbers-and-streams-as-meant)
  o="$examples/orchard.yaml"
  expect_exit 0 "$uavplan" plan "$o" --seed 010 --iterations 5 --islands 1 --out s --json
  [ "$(json out "d['seed']")" = 10 ] || fail "--seed 010 is $(json out "d['seed']")"
  expect_exit 0 "$uavplan" plan "$o" --seed 008 --iterations 5 --islands 1 --out s
  expect_exit 2 "$uavplan" plan "$o" --seed 0x10 --out s
  expect_exit 2 "$uavplan" plan "$o" --deadline nan --out s
  grep -q "deadline: expected a finite decimal number" err || fail "--deadline nan: $(cat err)"
  # stdout a full disk, closed: exit 4 and said.
  set +e; "$uavplan" world "$o" > /dev/full 2> err; code=$?; set -e
  [ "$code" -eq 4 ] && grep -q "cannot write to standard output" err || fail "/dev/full: exit $code, $(cat err)"
  set +e; "$uavplan" world "$o" >&- 2> err; code=$?; set -e
  [ "$code" -eq 4 ] && grep -q "cannot write to standard output" err || fail "closed stdout: exit $code, $(cat err)"
  # A folder name that is not UTF-8, with --json: one valid object, the name escaped.
  expect_exit 0 "$uavplan" plan "$o" --iterations 5 --islands 1 --out $'dir\xff' --json
  [ "$(json out "d['out']")" = 'dir\xff' ] || fail "the folder's name in the JSON: $(cat out | head -c 300)"
  ;;
unclear-cases-say-why)
  o="$examples/orchard.yaml"
  # A goal exactly on a tree's safety circle (r + r_safe).
  printf 'frame: enu\narea: {size_m: [40, 30], height_m: 20}\nstart: {x: 3, y: 15, agl_m: 2}\ngoal: {x: 37, y: 15, agl_m: 2}\nobstacles:\n  - {id: oak, x: 34.5, y: 15, radius_m: 2, height_m: 8}\n' > circle.yaml
  expect_exit 2 "$uavplan" plan circle.yaml --out c
  grep -q "goal: (37, 15, 2) is exactly on the safety circle of obstacle 'oak'" err || fail "on the circle: $(cat err)"
  # A decimal comma in the mission (agl_m: 2,5 is agl_m: 2 and a key '5' to YAML): said so.
  sed 's/^start: {x: 3, y: 15, agl_m: 2}/start: {x: 3, y: 15, agl_m: 2,5}/' circle.yaml > comma.yaml
  expect_exit 2 "$uavplan" plan comma.yaml --out cm
  grep -q "start.5: unknown key, .*(a decimal comma?" err || fail "a decimal comma: $(cat err)"
  # Start = goal: said, and no vehicle file.
  sed 's/^goal: .*/goal:  {lat: 12.233194, lon: 109.114557, agl_m: 2.0}/' "$o" > same.yaml
  expect_exit 2 "$uavplan" plan same.yaml --out g
  grep -q "is the start: a path from a point to itself is nothing to plan" err || fail "start = goal: $(cat err)"
  [ ! -e g/mission.waypoints ] || fail "start = goal wrote a vehicle file"
  # A visit point listed twice, or at the start: a leg from a point to itself (it ended the planner by SIGFPE).
  i="$examples/orchard-inspection.yaml"
  sed 's/^\(    - {id: inspect-02, tree: tree-02, side_deg: 90, standoff_m: 1.0, agl_m: 2.5}\)$/\1\n    - {id: again, tree: tree-02, side_deg: 90, standoff_m: 1.0, agl_m: 2.5}/' "$i" > twice.yaml
  expect_exit 2 "$uavplan" plan twice.yaml --out tw
  grep -q "visit.points\[1\]: 'again' .* is where visit.points\[0\] (inspect-02) is: list each point once" err ||
    fail "a point twice: $(cat err)"
  sed 's/^\(  points:\)$/\1\n    - {id: home, lat: 12.233194, lon: 109.114557, agl_m: 2.0}/' "$i" > at-start.yaml
  expect_exit 2 "$uavplan" plan at-start.yaml --out st
  grep -q "visit.points\[0\]: 'home' .* is the start: every flight begins there" err || fail "a point at the start: $(cat err)"
  [ ! -e tw/mission.waypoints ] && [ ! -e st/mission.waypoints ] || fail "a point from itself wrote a vehicle file"
  # Corners given as [lon, lat], or a start's lat and lon swapped: the distance, and the likely slip.
  printf 'frame: geodetic\narea: {corners: [[8.24, 50.08], [8.2404, 50.0805]], height_m: 20}\nstart: {lat: 50.0801, lon: 8.2403, agl_m: 2}\ngoal: {lat: 50.0802, lon: 8.2402, agl_m: 2}\n' > lonlat.yaml
  expect_exit 2 "$uavplan" world lonlat.yaml
  grep -q "start: is .* km from the area's south-west corner (at most 141 km); with lat and lon swapped, here or in area.corners (\[lat, lon\] pairs), it would lie in reach" err ||
    fail "corners as lon, lat: $(cat err)"
  printf 'frame: geodetic\narea: {corners: [[50.08, 8.24], [50.0805, 8.2404]], height_m: 20}\nstart: {lat: 8.2403, lon: 50.0801, agl_m: 2}\ngoal: {lat: 50.0802, lon: 8.2402, agl_m: 2}\n' > swapped.yaml
  expect_exit 2 "$uavplan" world swapped.yaml
  grep -q "start: is .* km from the area's south-west corner (at most 141 km); with lat and lon swapped, here or in area.corners (\[lat, lon\] pairs), it would lie in reach" err ||
    fail "start's lat, lon swapped: $(cat err)"
  # 5,000 points that leave the area by 99 km: refused at once, saying why.
  expect_exit 0 "$uavplan" plan "$o" --iterations 5 --islands 1 --out p
  python3 - p/result.json <<'PY'
import json, sys
w = json.load(open(sys.argv[1]))["waypoints_enu"]
s, g = w[0], w[-1]
pts = [s] + [[s[0] + (99000 if i % 2 else 0), s[1] + i * 0.01, s[2]] for i in range(1, 4999)] + [g]
open("far.csv", "w").write("\n".join(",".join(map(str, p)) for p in pts) + "\n")
PY
  expect_exit 2 timeout 60 "$uavplan" evaluate "$o" far.csv
  grep -q "far.csv: the path is .* km long; uavplan scores paths of at most 10000 km" err || fail "far: $(cat err)"
  ;;
enu-csv-in-metres)
  # An ENU mission's trees as a CSV: x and y are metres from the origin, as
  # the mission's own obstacles' are (they were read as lon/lat degrees,
  # "4236.4 km from the area's south-west corner"); lon/lat columns stay degrees.
  m='frame: enu\narea: {size_m: [60, 40], height_m: 20, origin: {lat: 48.1, lon: 11.5}}\nstart: {x: 3, y: 3, agl_m: 2}\ngoal: {x: 57, y: 37, agl_m: 2.5}\naltitude_band_m: [0.5, 4.0]\n'
  printf "$m"'obstacles_from: {file: trees.csv}\n' > m.yaml
  printf 'id,X,Y,radius_m,height_m\nm1,15,10,2,12\nm2,30.5,20,3,15\n' > trees.csv
  printf "$m"'obstacles_from: {file: trees-de.csv, decimal: comma}\n' > de.yaml
  printf 'id;x;y;radius_m;height_m\nm1;15;10;2;12\nm2;30,5;20;3;15\n' > trees-de.csv
  printf "$m"'obstacles_from: {file: trees-ll.csv}\n' > ll.yaml
  printf 'id,lon,lat,x,y,radius_m,height_m\nm1,11.5002,48.1001,0,0,2,12\n' > trees-ll.csv
  for f in m de; do
    expect_exit 0 "$uavplan" world $f.yaml
    [ "$(json out "[(o['id'], o['x'], o['y']) for o in d['obstacles']] == [('m1', 15, 10), ('m2', 30.5, 20)]")" = True ] ||
      fail "$f: x, y not read as metres: $(cat out)"
  done
  expect_exit 0 "$uavplan" world ll.yaml
  [ "$(json out "abs(d['obstacles'][0]['x'] - 14.9) < 0.1 and abs(d['obstacles'][0]['y'] - 11.1) < 0.1")" = True ] ||
    fail "lon/lat beside x/y: $(cat out)"
  expect_exit 0 "$uavplan" plan m.yaml --iterations 10 --islands 1 --out p
  ;;
what-was-read-is-said)
  # Trees whose radius or height cell is empty (a survey's gap) take obstacles_from's default, and a
  # note names them (they were planned with it silently); a tree without the column at all is the
  # documented default, and no note. A polygon field's corners are in `world`'s JSON.
  printf 'id,lat,lon,radius_m,height_m\nT1,50.0801,8.2402,,8\nT2,50.0802,8.2405,1.5,\nT3,50.0803,8.2407,1.2,7\n' > gaps.csv
  printf 'id,lat,lon\nT1,50.0801,8.2402\n' > nocols.csv
  for f in gaps nocols; do
    printf 'frame: geodetic\narea: {corners: [[50.08, 8.24], [50.0805, 8.2404], [50.0801, 8.2409]], height_m: 20}\nstart: {lat: 50.08005, lon: 8.2403, agl_m: 2}\ngoal: {lat: 50.0802, lon: 8.24055, agl_m: 2}\nobstacles_from: {file: %s.csv, radius_m: 1.0, height_m: 6.0}\n' $f > $f.yaml
  done
  expect_exit 0 "$uavplan" plan gaps.yaml --iterations 5 --islands 1 --out g --json
  [ "$(json out "sum(n.startswith('gaps.csv: 1 of 3 obstacles has an empty ') for n in d['notes'])")" = 2 ] ||
    fail "the empty cells are not said: $(json out "d['notes']")"
  json out "d['notes']" | grep -q "empty radius_m cell ('T1'): planned with obstacles_from's radius_m (1 m)" || fail "T1: $(json out "d['notes']")"
  json out "d['notes']" | grep -q "empty height_m cell ('T2'): planned with obstacles_from's height_m (6 m)" || fail "T2: $(json out "d['notes']")"
  expect_exit 0 "$uavplan" plan nocols.yaml --iterations 5 --islands 1 --out n --json
  [ "$(json out "[x for x in d['notes'] if 'empty' in x]")" = "[]" ] || fail "a note for no column: $(json out "d['notes']")"
  expect_exit 0 "$uavplan" world gaps.yaml
  [ "$(json out "len(d['area_polygon']) == 3 and d['area_polygon'][0] == [0.0, 0.0]")" = True ] ||
    fail "world has no corners: $(head -c 300 out)"
  ;;
*) fail "unknown case $case" ;;
esac
echo "ok: $case"
