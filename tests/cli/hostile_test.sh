#!/usr/bin/env bash
# Hostile input: data that must never become code, files and geodata built to
# crash, hang or grow the process.
# Usage: hostile_test.sh UAVPLAN EXAMPLES DATA CASE
set -euo pipefail
uavplan=$1 examples=$2 data=$3 case=$4
. "$(dirname "$0")/cli_work_lib.sh"

case $case in
no-code-from-data)
  # A mission name and an --out path that would run commands if pasted into gnuplot or a shell.
  # (A newline, for gnuplot's "!" shell escape at the start of a line, is a
  # control character: refused at load, naming the key.)
  sed "s|^name: .*|name: \"x'.system('touch $work/pwned1').'\\\\n!touch $work/pwned2\"|" "$examples/orchard.yaml" > "$work/nl.yaml"
  expect_exit 2 "$uavplan" plan "$work/nl.yaml" --out "$work/o"
  grep -q "name: contains a control character" "$work/err" || fail "a newline in the name: $(cat "$work/err")"
  sed "s|^name: .*|name: \"x'.system('touch $work/pwned1').' ; !touch $work/pwned2\"|" "$examples/orchard.yaml" > "$work/m.yaml"
  grep -q "system(" "$work/m.yaml" || fail "the test mission lost its payload"
  expect_exit 0 "$uavplan" plan "$work/m.yaml" --out "$work/o'\$(touch $work/pwned3)\`touch $work/pwned4\`"
  ls "$work"/pwned* 2>/dev/null && fail "a command from the data ran"
  [ -s "$work/o'\$(touch $work/pwned3)\`touch $work/pwned4\`/top-view.svg" ] || fail "no plot"
  ;;
hostile-files)
  mkfifo "$work/fifo.yaml"
  expect_exit 2 timeout 10 "$uavplan" plan "$work/fifo.yaml" --out "$work/o"
  grep -q "not a regular file" "$work/err" || fail "fifo: $(cat "$work/err")"
  expect_exit 2 timeout 10 "$uavplan" plan /dev/zero --out "$work/o"
  grep -q "not a regular file" "$work/err" || fail "/dev/zero: $(cat "$work/err")"
  expect_exit 2 "$uavplan" plan "$examples/orchard.yaml" --seed -1 --out "$work/o"
  expect_exit 2 "$uavplan" plan "$examples/orchard.yaml" --algorithm nope --out "$work/o"
  grep -q "expected one of gepso" "$work/err" || fail "unknown algorithm does not list the valid ones"
  expect_exit 2 "$uavplan" plan "$examples/orchard.yaml" --islands 256 --particles 10000 --waypoints 64 --out "$work/o"
  grep -q "MiB" "$work/err" || fail "no memory budget message"
  ;;
hostile-geodata)
  # GDAL as a reader of local files only (issue 18): a VRT (it could name
  # MEM:::, /vsicurl/ or Python), a FIFO sidecar, an empty source, control
  # characters in ids. Each a clear error, exit 2, within seconds.
  g="$work/g"; mkdir -p "$g"
  cp "$examples/orchard-geodata.yaml" "$examples/orchard-trees.kml" "$examples/orchard-dem.tif" "$g/"
  expect_exit 0 "$uavplan" plan "$g/orchard-geodata.yaml" --iterations 5 --islands 1 --out "$work/o"
  python3 -m http.server 0 --bind 127.0.0.1 --directory "$g" > "$work/http.log" 2>&1 & http=$!
  sleep 1
  port=$(python3 - "$http" <<'PY'
import os, re, sys
for l in open(f"/proc/{sys.argv[1]}/net/tcp").read().splitlines()[1:]:
    f = l.split()
    if f[3] == "0A":  # LISTEN
        print(int(f[1].split(":")[1], 16)); break
PY
)
  printf '<VRTDataset rasterXSize="10" rasterYSize="10"><SRS>EPSG:4326</SRS><GeoTransform>109.1,0.001,0,12.24,0,-0.001</GeoTransform><VRTRasterBand dataType="Float32" band="1"><SimpleSource><SourceFilename>/vsicurl/http://127.0.0.1:%s/orchard-dem.tif</SourceFilename><SourceBand>1</SourceBand></SimpleSource></VRTRasterBand></VRTDataset>\n' "$port" > "$g/dem.vrt"
  sed 's/dem: orchard-dem.tif/dem: dem.vrt/' "$g/orchard-geodata.yaml" > "$g/vrt.yaml"
  expect_exit 2 timeout 20 "$uavplan" plan "$g/vrt.yaml" --out "$work/o"
  grep -q "dem.vrt: a GDAL virtual raster (VRT), refused on purpose: a VRT can open other files" "$work/err" || fail "vrt: $(cat "$work/err")"
  kill "$http"; wait "$http" 2>/dev/null || true
  ! grep -q "GET " "$work/http.log" || fail "uavplan sent an HTTP request: $(cat "$work/http.log")"
  # A .plan with one waypoint moved to Peru (the far side of the Earth would
  # fold onto the field in the local frame): refused, naming the item.
  expect_exit 0 "$uavplan" plan "$examples/orchard.yaml" --iterations 5 --islands 1 --out "$work/p"
  python3 - "$work/p/mission.plan" "$work/peru.plan" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
nav = [i for i in p["mission"]["items"] if i["command"] == 16]
nav[1]["params"][4], nav[1]["params"][5] = -12.1, -76.9
json.dump(p, open(sys.argv[2], "w"))
PY
  expect_exit 2 "$uavplan" evaluate "$examples/orchard.yaml" "$work/peru.plan"
  grep -q "km from the mission's area" "$work/err" || fail "a waypoint in Peru: $(cat "$work/err")"
  # A FIFO where GDAL would look for a sidecar: refused, not a hang.
  mkfifo "$g/orchard-dem.tif.aux.xml"
  expect_exit 2 timeout 20 "$uavplan" plan "$g/orchard-geodata.yaml" --out "$work/o"
  grep -q "orchard-dem.tif.aux.xml beside it is not a regular file" "$work/err" || fail "fifo sidecar: $(cat "$work/err")"
  rm "$g/orchard-dem.tif.aux.xml"
  # A source with no features: an error unless allowed.
  printf 'lon,lat,radius_m,height_m\n' > "$g/none.csv"
  sed 's/file: orchard-trees.kml/file: none.csv/' "$g/orchard-geodata.yaml" > "$g/none.yaml"
  expect_exit 2 "$uavplan" plan "$g/none.yaml" --out "$work/o"
  grep -q "none.csv: no features (say allow_empty: true" "$work/err" || fail "empty source: $(cat "$work/err")"
  sed 's/file: none.csv/file: none.csv\n  allow_empty: true/' "$g/none.yaml" > "$g/allowed.yaml"
  expect_exit 0 "$uavplan" plan "$g/allowed.yaml" --iterations 5 --islands 1 --out "$work/o"
  # Control characters: refused in the mission, escaped from geodata.
  python3 -c 'import sys; print(open(sys.argv[1]).read().replace("id: tree-01", "id: \"tree\\e[2Kok\""), end="")' \
    "$examples/orchard.yaml" > "$g/esc.yaml"
  expect_exit 2 "$uavplan" plan "$g/esc.yaml" --out "$work/o"
  grep -q "contains a control character" "$work/err" || fail "control character in an id: $(cat "$work/err")"
  # (a radius of 0, so that the error names the id: OSC 52 would set the clipboard)
  printf 'lon,lat,radius_m,height_m,id\n109.1148,12.2333,0,6,"a\033]52;c;cm0gLXJmIH4=\007b"\n' > "$g/esc.csv"
  sed 's/file: orchard-trees.kml/file: esc.csv/' "$g/orchard-geodata.yaml" > "$g/escgeo.yaml"
  expect_exit 2 "$uavplan" plan "$g/escgeo.yaml" --iterations 5 --islands 1 --out "$work/o"
  ! grep -q $'\033' "$work/out" "$work/err" || fail "a raw ESC reached the terminal: $(cat -v "$work/err")"
  grep -q 'x1b' "$work/err" || fail "the id is not shown escaped: $(cat "$work/err")"
  # A GeoPackage layer that is a view with a recursive CTE (SQLite would run it
  # forever): refused by name. A complex-valued DEM: refused, not read.
  ogr2ogr -q -f GPKG "$g/view.gpkg" "$g/orchard-trees.kml"
  python3 - "$g/view.gpkg" <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
table, geom = db.execute("SELECT table_name, column_name FROM gpkg_geometry_columns").fetchone()
db.execute(f'CREATE VIEW forever AS WITH RECURSIVE n(k) AS (SELECT 1 UNION ALL SELECT k + 1 FROM n) '
           f'SELECT t.* FROM "{table}" t, n')
db.execute("INSERT INTO gpkg_contents (table_name, data_type, identifier, srs_id) VALUES ('forever', 'features', 'forever', 4326)")
db.execute("INSERT INTO gpkg_geometry_columns VALUES ('forever', ?, 'POINT', 4326, 0, 0)", (geom,))
db.commit()
PY
  sed 's/file: orchard-trees.kml/file: view.gpkg/' "$g/orchard-geodata.yaml" > "$g/view.yaml"
  expect_exit 2 timeout 30 "$uavplan" world "$g/view.yaml"
  grep -q "view.gpkg: layer forever is a view" "$work/err" || fail "a GeoPackage view: $(cat "$work/err")"
  gdal_translate -q -ot CFloat64 "$g/orchard-dem.tif" "$g/complex.tif"
  sed 's/dem: orchard-dem.tif/dem: complex.tif/' "$g/orchard-geodata.yaml" > "$g/complex.yaml"
  expect_exit 2 "$uavplan" world "$g/complex.yaml"
  grep -q "complex.tif: its cells are complex numbers (CFloat64)" "$work/err" || fail "a CFloat64 DEM: $(cat "$work/err")"
  ;;
*) fail "unknown case $case" ;;
esac
echo "ok: $case"
