#!/usr/bin/env python3
"""An ENU mission with area.origin, planned to vehicle files: every position
of mission.waypoints, mission.plan, mission-path.geojson and mission.kml,
taken back to ENU metres through the origin by this script's own WGS 84
arithmetic (geodetic -> ECEF -> the origin's tangent plane; checked against
PROJ's topocentric conversion through gdaltransform), matches result.json's
waypoints_enu within what the file's digits allow. Then `uavplan evaluate`
of each vehicle file, of result.json and of a CSV of the plan's own points
gives the plan's verdict, check by check, and its length within what those
position errors allow.

usage: check_enu_origin.py OUT_DIR LAT0 LON0 REF_ALT_M GROUND_AMSL_M UAVPLAN MISSION"""
import json, math, os, re, subprocess, sys, tempfile

A, F = 6378137.0, 1 / 298.257223563  # WGS 84
E2 = F * (2 - F)
# The largest metres per degree anywhere: of latitude at the poles (M), of
# longitude at the equator (N); a rounding of d degrees is at most d times these.
M_PER_DEG_LAT = math.radians(1) * A * (1 - E2) / (1 - E2) ** 1.5
M_PER_DEG_LON = math.radians(1) * A
# float64 arithmetic on ECEF coordinates of 6.4e6 m (2.2e-16 relative, a few
# dozen operations: about 1e-8 m), and the tangent plane against the ellipsoid
# at ref_alt_m (the writer places (x, y) on the plane at z = 0, the reader at
# h = ref_alt_m: they differ horizontally by r^3 / (2 R^2) = 5e-9 m at this
# field's 72 m diagonal). 1e-6 m bounds both with 100x to spare, and is 10^4
# times below 1e-7 deg (1 cm), the least a wrong formula would move a point.
SLACK_M = 1e-6
VERDICT = ("feasible", "collision_free", "above_terrain", "within_band", "inside_area", "within_limits",
           "within_battery", "flyable")


def ecef(lat, lon, h):
    p, l = math.radians(lat), math.radians(lon)
    n = A / math.sqrt(1 - E2 * math.sin(p) ** 2)
    return ((n + h) * math.cos(p) * math.cos(l), (n + h) * math.cos(p) * math.sin(l), (n * (1 - E2) + h) * math.sin(p))


def to_enu(origin, lat, lon, amsl):
    """(x east, y north) on the origin's tangent plane, z = AMSL - ref_alt_m (docs/mission-file.md, "Frames and
    heights": heights are plain offsets; only the horizontal position goes through the ellipsoid)."""
    lat0, lon0, ref = origin
    (x0, y0, z0), (x1, y1, z1) = ecef(lat0, lon0, ref), ecef(lat, lon, ref)
    dx, dy, dz = x1 - x0, y1 - y0, z1 - z0
    p, l = math.radians(lat0), math.radians(lon0)
    east = -math.sin(l) * dx + math.cos(l) * dy
    north = -math.sin(p) * math.cos(l) * dx - math.sin(p) * math.sin(l) * dy + math.cos(p) * dz
    return east, north, amsl - ref


def proj_enu(origin, points):
    """The same horizontal conversion by PROJ (a second method, for this script's own arithmetic)."""
    lat0, lon0, ref = origin
    pipeline = (f"+proj=pipeline +step +proj=unitconvert +xy_in=deg +xy_out=rad +step +proj=cart +ellps=WGS84 "
                f"+step +proj=topocentric +ellps=WGS84 +lat_0={lat0!r} +lon_0={lon0!r} +h_0={ref!r}")
    text = "".join(f"{lon!r} {lat!r} {ref!r}\n" for lat, lon, *_ in points)
    out = subprocess.run(["gdaltransform", "-ct", pipeline], input=text, capture_output=True, text=True, check=True)
    return [tuple(map(float, line.split()[:2])) for line in out.stdout.splitlines()]


def decimals(text):
    return len(text.split(".")[1]) if "." in text else 0


def rounding(text):
    """Half a unit of the last digit written."""
    return 0.5 * 10.0 ** -decimals(text)


def compare(name, origin, got, want, eps_of):
    """got: (lat, lon, amsl, (lat_text, lon_text, z_error_m)); each point within its own bound of want."""
    assert len(got) == len(want), f"{name}: {len(got)} positions, result.json has {len(want)}"
    worst, bound = 0.0, 0.0
    for i, ((lat, lon, amsl, texts), w) in enumerate(zip(got, want)):
        e = to_enu(origin, lat, lon, amsl)
        d = math.dist(e, w)
        eps = eps_of(texts)
        assert d <= eps, (f"{name}: waypoint {i} comes back at ({e[0]:.4f}, {e[1]:.4f}, {e[2]:.4f}), "
                          f"{d * 1000:.3f} mm from result.json's ({w[0]:.4f}, {w[1]:.4f}, {w[2]:.4f}); "
                          f"its digits allow {eps * 1000:.4f} mm")
        worst, bound = max(worst, d), max(bound, eps)
    print(f"{name}: {len(got)} positions back in ENU, worst {worst * 1e3:.4f} mm (digits allow {bound * 1e3:.4f} mm)")
    return bound


def horizontal(texts):
    lat_text, lon_text = texts[0], texts[1]
    return math.hypot(rounding(lat_text) * M_PER_DEG_LAT, rounding(lon_text) * M_PER_DEG_LON)


def main(out_dir, lat0, lon0, ref_alt, ground, uavplan, mission):
    origin = (float(lat0), float(lon0), float(ref_alt))
    ground = float(ground)
    path = lambda name: os.path.join(out_dir, name)
    r = json.load(open(path("result.json")))
    want = [tuple(p) for p in r["waypoints_enu"]]
    bounds = {}

    # mission.waypoints: tab-separated; row 0 is home (AMSL), the rest frame 3, relative to home.
    rows = [l.split("\t") for l in open(path("mission.waypoints")).read().splitlines()[1:]]
    home_text = rows[0][10]
    got = [(float(c[8]), float(c[9]), float(home_text) + float(c[10]), (c[8], c[9], rounding(home_text) +
            rounding(c[10]))) for c in rows[1:] if c[3] in ("16", "22")]
    bounds["mission.waypoints"] = compare("mission.waypoints", origin, got, want,
                                          lambda t: math.hypot(horizontal(t), t[2]) + SLACK_M)

    # mission.plan: JSON numbers as doubles (written to round-trip): no rounding, only the slack.
    plan = json.load(open(path("mission.plan")))
    home = plan["mission"]["plannedHomePosition"]
    items = [i for i in plan["mission"]["items"] if i["command"] in (16, 22)]
    got = [(i["params"][4], i["params"][5], home[2] + i["params"][6], None) for i in items]
    bounds["mission.plan"] = compare("mission.plan", origin, got, want, lambda t: SLACK_M)
    # This script's conversion against PROJ's, on the same points.
    for (lat, lon, amsl, _), (pe, pn) in zip(got, proj_enu(origin, got)):
        e = to_enu(origin, lat, lon, amsl)
        assert math.hypot(e[0] - pe, e[1] - pn) <= SLACK_M, f"this script and PROJ disagree: {e} vs {(pe, pn)}"
    print(f"the conversion agrees with PROJ's topocentric one within {SLACK_M * 1e6:.0f} um on {len(got)} points")

    # mission-path.geojson: [lon, lat, AMSL], JSON numbers as doubles, like mission.plan's.
    line = json.load(open(path("mission-path.geojson")))["features"][0]["geometry"]["coordinates"]
    got = [(la, lo, z, None) for lo, la, z in line]
    compare("mission-path.geojson", origin, got, want, lambda t: SLACK_M)

    # mission.kml: the path relativeToGround, over flat ground at GROUND_AMSL_M.
    kml = open(path("mission.kml")).read()
    folder = re.search(r"<name>path</name>.*?<coordinates>(.*?)</coordinates>", kml, re.S).group(1)
    got = []
    for c in folder.split():
        lo, la, agl = c.split(",")
        got.append((float(la), float(lo), ground + float(agl), (la, lo, rounding(agl))))
    compare("mission.kml path", origin, got, want, lambda t: math.hypot(horizontal(t), t[2]) + SLACK_M)

    # evaluate: the plan's verdict, check by check, and its length. A path
    # whose points are each within eps of the plan's has a length within
    # 2 eps per segment of the plan's (the triangle inequality, per segment).
    tmp = tempfile.TemporaryDirectory()
    csv = os.path.join(tmp.name, "plan-points.csv")
    with open(csv, "w") as f:
        for p in want:
            f.write(",".join(repr(v) for v in p) + "\n")
    segments = len(want) - 1
    length = r["length_m"]
    files = [("result.json", 1e-9 * length), ("plan-points.csv", 1e-9 * length)]
    files += [(n, 2 * segments * bounds[n] + 1e-9 * length) for n in ("mission.waypoints", "mission.plan")]
    for name, tol in files:
        run = subprocess.run([uavplan, "evaluate", mission, csv if name == "plan-points.csv" else path(name)],
                             capture_output=True, text=True)
        assert run.returncode == 0, f"evaluate {name}: exit {run.returncode}, the plan was flyable: {run.stderr}"
        e = json.loads(run.stdout)
        for k in VERDICT:
            assert e[k] == r[k], f"evaluate {name}: {k} is {e[k]}, the plan's result.json says {r[k]}"
        assert abs(e["length_m"] - length) <= tol, (f"evaluate {name}: length {e['length_m']!r} m, the plan's "
                                                   f"{length!r} m: {abs(e['length_m'] - length):.3g} m off, "
                                                   f"allowed {tol:.3g} m")
        print(f"evaluate {name}: flyable as planned, length {abs(e['length_m'] - length):.2g} m off "
              f"(allowed {tol:.2g} m)")
    tmp.cleanup()
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
