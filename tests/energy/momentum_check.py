#!/usr/bin/env python3
"""An independent check of a plan's speeds (issue 16): cost-model.md 4c-4e
written again from the text, in plain Python, and a different optimiser.

Reads a plan's result.json, flies its waypoints at its speeds_mps with this
re-implementation, and checks:
  1. the energy and flight time equal result.json's (1e-6 relative): the two
     implementations agree;
  2. the plan's energy is within --within (default 1 %) of the best this
     script finds by optimising the speeds on the same route itself
     (coordinate grid search, then a shrinking pattern search, from two
     starts);
  3. with --fixed-speed V --saving S: the plan uses at least S (a fraction)
     less energy than the same route flown at V everywhere.
The vehicle is the default one of cost-model.md (a 3DR Solo class
quadcopter) with the mission's speed range, wind and limits given as options.

usage: momentum_check.py RESULT_JSON --range VMIN VMAX [--wind SPEED FROM_DEG]
                         [--fixed-speed V --saving S] [--within F]"""
import argparse, json, math, sys

G = 9.81
GL8 = [(-0.9602898564975362, 0.1012285362903763), (-0.7966664774136267, 0.2223810344533745),
       (-0.5255324099163290, 0.3137066458778873), (-0.1834346424956498, 0.3626837833783620),
       (0.1834346424956498, 0.3626837833783620), (0.5255324099163290, 0.3137066458778873),
       (0.7966664774136267, 0.2223810344533745), (0.9602898564975362, 0.1012285362903763)]


class Vehicle:
    def __init__(self, wind, a_max=2.5, climb=2.5, descent=1.5, airspeed_max=15.0):
        self.m, self.n, self.R, self.S = 1.5, 4, 0.127, 0.043
        self.P0, self.Utip, self.kappa, self.rho, self.Pav = 66.0, 60.0, 1.15, 1.225, 0.0
        self.A = self.n * math.pi * self.R ** 2
        T = self.m * G
        vh = math.sqrt(T / (2 * self.rho * self.A))
        self.eta = (self.kappa * T * vh + self.P0) / (222.0 - self.Pav)
        self.wind, self.a_max, self.climb, self.descent, self.u_max = wind, a_max, climb, descent, airspeed_max

    def induced(self, ut, up, vh2):
        f = lambda v: v * math.sqrt(up * up + (ut + v) ** 2) - vh2
        b = max(0.0, -ut)
        if f(b) <= 0:  # bisection from the convex side (a different method than the C++ Newton)
            lo, hi = b, math.sqrt(vh2) + b
            while f(hi) < 0:
                hi *= 2
        else:  # windmill: scan for the largest sign change below -ut, then bisect
            lo, hi, steps = 0.0, b, 4000
            for i in range(steps, 0, -1):
                x0, x1 = b * (i - 1) / steps, b * i / steps
                if f(x0) < 0 <= f(x1):
                    lo, hi = x0, x1
                    break
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if mid <= lo or mid >= hi:
                break
            lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
        return hi

    def power(self, v, a):
        u = [v[i] - self.wind[i] for i in range(3)]
        un = math.sqrt(sum(x * x for x in u))
        F = [self.m * a[i] + 0.5 * self.rho * self.S * un * u[i] for i in range(3)]
        F[2] += self.m * G
        T = math.sqrt(sum(x * x for x in F))
        t = [x / T for x in F]
        ut = sum(u[i] * t[i] for i in range(3))
        up = math.sqrt(sum((u[i] - ut * t[i]) ** 2 for i in range(3)))
        vi = self.induced(ut, up, T / (2 * self.rho * self.A))
        Ps = T * (ut + self.kappa * vi) + self.P0 * (1 + 3 * up * up / self.Utip ** 2)
        return max(Ps, self.P0) / self.eta + self.Pav

    def fly(self, path, speeds):
        legs = []
        for j in range(len(path) - 1):
            d = [path[j + 1][i] - path[j][i] for i in range(3)]
            L = math.sqrt(sum(x * x for x in d))
            if L == 0:
                continue
            d = [x / L for x in d]
            V = speeds[j]
            if d[2] > 0:
                V = min(V, self.climb / d[2])
            if d[2] < 0:
                V = min(V, self.descent / -d[2])
            legs.append((d, L, V))
        M = len(legs)
        if M == 0:
            return 0.0, 0.0, 0.0
        a = self.a_max
        c = [0.0] * (M + 1)
        for j in range(1, M):
            cos = sum(legs[j - 1][0][i] * legs[j][0][i] for i in range(3))
            c[j] = min(legs[j - 1][2], legs[j][2]) * max(0.0, cos)
        for j in range(M - 1, -1, -1):
            c[j] = min(c[j], math.sqrt(c[j + 1] ** 2 + 2 * a * legs[j][1]))
        for j in range(M):
            c[j + 1] = min(c[j + 1], math.sqrt(c[j] ** 2 + 2 * a * legs[j][1]))
        E = time = airspeed = 0.0
        for j, (d, L, V) in enumerate(legs):
            p = min(V, math.sqrt((2 * a * L + c[j] ** 2 + c[j + 1] ** 2) / 2))
            cruise = max(0.0, L - (p * p - c[j] ** 2) / (2 * a) - (p * p - c[j + 1] ** 2) / (2 * a))
            for s0, s1 in ((c[j], p), (p, c[j + 1])):
                if s0 == s1:
                    continue
                sign = 1 if s1 > s0 else -1
                tau = abs(s1 - s0) / a
                E += tau / 2 * sum(w * self.power([(s0 + (s1 - s0) * (1 + x) / 2) * di for di in d],
                                                  [sign * a * di for di in d]) for x, w in GL8)
                time += tau
            if cruise > 0:
                E += self.power([p * di for di in d], [0, 0, 0]) * cruise / p
                time += cruise / p
            for s in (c[j], p, c[j + 1]):
                airspeed = max(airspeed, math.sqrt(sum((s * d[i] - self.wind[i]) ** 2 for i in range(3))))
        return E, time, airspeed

    def speed_cap(self, a, b, vmax):
        """The highest speed on segment a-b within vmax and the airspeed limit."""
        d = [b[i] - a[i] for i in range(3)]
        L = math.sqrt(sum(x * x for x in d))
        if L == 0:
            return vmax
        d = [x / L for x in d]
        dw = sum(d[i] * self.wind[i] for i in range(3))
        disc = dw * dw - sum(w * w for w in self.wind) + self.u_max ** 2
        return min(vmax, dw + math.sqrt(disc)) if disc >= 0 else 0.0


def optimise(vehicle, path, lo, hi, start):
    n = len(path) - 1
    cap = [max(lo, vehicle.speed_cap(path[j], path[j + 1], hi)) for j in range(n)]
    energy = lambda v: vehicle.fly(path, v)[0]
    best_v, best_e = None, math.inf
    for init in (start, [0.5 * (lo + cap[j]) for j in range(n)]):
        v = [min(max(x, lo), cap[j]) for j, x in enumerate(init)]
        e = energy(v)
        for _ in range(2):  # coordinate sweeps on a 0.5 m/s grid
            for j in range(n):
                k = lo
                while k <= cap[j] + 1e-9:
                    t = list(v)
                    t[j] = k
                    et = energy(t)
                    if et < e:
                        v, e = t, et
                    k += 0.5
        step = 0.2
        while step > 1e-3:  # pattern search: one speed, then neighbours together
            improved = False
            for j in range(n):
                for moves in (((j, 1),), ((j, 1), (j + 1, 1))):
                    if moves[-1][0] >= n:
                        continue
                    for sign in (1, -1):
                        t = list(v)
                        for k, _ in moves:
                            t[k] = min(max(t[k] + sign * step, lo), cap[k])
                        et = energy(t)
                        if et < e - 1e-12:
                            v, e, improved = t, et, True
            if not improved:
                step /= 2
        if e < best_e:
            best_v, best_e = v, e
    return best_v, best_e


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("result")
    ap.add_argument("--range", nargs=2, type=float, required=True)
    ap.add_argument("--wind", nargs=2, type=float, default=(0.0, 0.0))
    ap.add_argument("--fixed-speed", type=float)
    ap.add_argument("--saving", type=float, default=0.5)
    ap.add_argument("--within", type=float, default=0.01)
    a = ap.parse_args()
    r = json.load(open(a.result))
    phi = math.radians(a.wind[1])
    vehicle = Vehicle([-a.wind[0] * math.sin(phi), -a.wind[0] * math.cos(phi), 0.0])
    path = [tuple(p) for p in r["waypoints_enu"]]
    speeds = [s if s > 0 else 1.0 for s in r["speeds_mps"]]
    E, time, airspeed = vehicle.fly(path, speeds)
    assert abs(E / r["energy_J"] - 1) < 1e-6, f"energy: this check {E} J, result.json {r['energy_J']} J"
    assert abs(time / r["flight_time_s"] - 1) < 1e-6, f"time: this check {time} s, result.json {r['flight_time_s']} s"
    assert airspeed <= vehicle.u_max + 1e-6, f"airspeed {airspeed} m/s above the limit"
    _, best = optimise(vehicle, path, a.range[0], a.range[1], speeds)
    print(f"plan {E:.1f} J, independent best on the same route {best:.1f} J ({100 * (E / best - 1):+.3f} %)")
    assert E <= best * (1 + a.within), f"the plan's speeds use {100 * (E / best - 1):.2f} % more than the best found"
    if a.fixed_speed:
        fixed = vehicle.fly(path, [a.fixed_speed] * (len(path) - 1))[0]
        print(f"at {a.fixed_speed} m/s fixed: {fixed:.1f} J; the plan saves {100 * (1 - E / fixed):.1f} %")
        assert E <= (1 - a.saving) * fixed, f"saves only {100 * (1 - E / fixed):.1f} % against {a.fixed_speed} m/s"
    return 0


if __name__ == "__main__":
    sys.exit(main())
