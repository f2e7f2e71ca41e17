#!/usr/bin/env python3
"""Writes the field-data example next to this script:
- orchard-trees.kml: the orchard's 29 trees as Google Earth placemarks, with
  radius_m and height_m as ExtendedData (what a survey would export);
- orchard-dem.tif: a small GeoTIFF DEM of a low hill under the orchard, in
  UTM zone 49N (EPSG:32649), so loading it exercises reprojection;
- orchard-geodata.yaml: the mission that loads both.
It runs GDAL's own tools (gdaltransform, gdal_translate) with fixed
arguments, never through a shell."""
import math, os, re, subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
orchard = open(os.path.join(HERE, "orchard.yaml")).read()
trees = re.findall(r"\{id: (tree-\d+), lat: ([\d.]+), lon: ([\d.]+), radius_m: ([\d.]+), height_m: ([\d.]+)\}", orchard)

with open(os.path.join(HERE, "orchard-trees.kml"), "w") as k:
    k.write('<?xml version="1.0" encoding="UTF-8"?>\n<kml xmlns="http://www.opengis.net/kml/2.2">\n<Document>\n'
            '<name>orchard trees (survey)</name>\n')
    for tid, lat, lon, r, h in trees:
        k.write(f'<Placemark><name>{tid}</name><ExtendedData><Data name="radius_m"><value>{r}</value></Data>'
                f'<Data name="height_m"><value>{h}</value></Data></ExtendedData>'
                f'<Point><coordinates>{lon},{lat},0</coordinates></Point></Placemark>\n')
    k.write('</Document>\n</kml>\n')

# The DEM: 2 m cells in UTM over the area and a margin; a 3 m hill in the middle.
sw, ne = (12.232900, 109.114300), (12.233800, 109.115450)
out = subprocess.run(["gdaltransform", "-s_srs", "EPSG:4326", "-t_srs", "EPSG:32649"],
                     input=f"{sw[1]} {sw[0]}\n{ne[1]} {ne[0]}\n", capture_output=True, text=True, check=True)
(x0, y0, _), (x1, y1, _) = [tuple(map(float, l.split())) for l in out.stdout.strip().split("\n")]
cell = 2.0
cols, rows = int((x1 - x0) / cell) + 1, int((y1 - y0) / cell) + 1
cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
asc = os.path.join(HERE, "orchard-dem.asc.tmp")
with open(asc, "w") as f:
    f.write(f"ncols {cols}\nnrows {rows}\nxllcorner {x0:.3f}\nyllcorner {y0:.3f}\ncellsize {cell}\n")
    for r in range(rows):
        y = y0 + (rows - 1 - r + 0.5) * cell
        f.write(" ".join(f"{10 + 3 * math.exp(-((x0 + (c + 0.5) * cell - cx) ** 2 + (y - cy) ** 2) / (2 * 25.0 ** 2)):.3f}"
                         for c in range(cols)) + "\n")
subprocess.run(["gdal_translate", "-q", "-of", "GTiff", "-ot", "Float32", "-a_srs", "EPSG:32649", "-co", "COMPRESS=DEFLATE",
                asc, os.path.join(HERE, "orchard-dem.tif")], check=True)
os.remove(asc)

mission = orchard.split("obstacles:")[0].split("\n")
mission = "\n".join(l for l in mission if not l.startswith("#"))
mission = mission.replace("name: nha-trang-orchard", "name: nha-trang-orchard-field-data")
mission = mission.replace("ref_alt_m: 0.0", "ref_alt_m: 10.0")
mission = mission.replace("terrain: {flat_m: 0.0}", "terrain: {dem: orchard-dem.tif}   # GeoTIFF, UTM 49N, elevations AMSL")
tail = orchard.split("vehicle:")[1]
with open(os.path.join(HERE, "orchard-geodata.yaml"), "w") as f:
    f.write("# The orchard mission with its field data loaded through GDAL: trees from a\n"
            "# Google Earth KML, terrain from a GeoTIFF DEM (written by make_geodata.py).\n")
    f.write(mission + "obstacles_from:\n  file: orchard-trees.kml   # placemarks; radius_m, height_m as ExtendedData\n"
            "  radius_m: 1.5             # defaults for placemarks without them\n  height_m: 6.0\nvehicle:" + tail)
