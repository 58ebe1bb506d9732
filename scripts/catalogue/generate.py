#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Generates a catalogue of N small parts for `glassgrind check` at scale.

Each part is a folder holding its part program (.ngc, G1/G2/G3) and a
scenario.toml whose [expect] rows are true by construction: the number of
convex corners, the corner's half angle phi and eq 2's d = d_c / sin(phi), the
exact wheel-centre path length of a contour without corners (its length plus
2 pi R_T plus the lead-in and lead-out), lower bounds that follow from
geometry (the centre path of a convex part is at least its perimeter long, and
takes at least that length over v_max), and the removal engine's bounds
(no overcut, area conserved). The families, in turn: rectangles of varied
size, rounded rectangles, chamfered rectangles, racetracks, four-centre ovals
and circles.

The parts are small and the interpolation period coarse (0.01 s), so that one
scenario takes about 0.1 to 1 s; check writes no report folders unless given
--reports. The layout is OUT/<family>/<bucket of 100>/<part>/, found by
`glassgrind check OUT` at any depth.

  python3 scripts/catalogue/generate.py OUT -n 500 [--seed 1] [--no-removal]

Standard library only. OUT must be new, empty, or an earlier catalogue (it
holds catalogue.json), which is then replaced.
"""
import argparse
import json
import math
import os
import random
import shutil
import sys

RT, DC, VMAX_MM_MIN, AX, AY, LEAD = 75.0, 0.13, 3600.0, 50.0, 50.0, 5.0
VMAX = VMAX_MM_MIN / 60.0  # mm/s
FAMILIES = ("rectangle", "rounded", "chamfered", "racetrack", "oval", "circle")
MANIFEST = "catalogue.json"


def num(v):
    """A coordinate as G-code writes it: 9 decimals at most, no trailing zeros."""
    s = f"{v:.9f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def program(title, moves):
    return "\n".join(["%", f"({title})", "G21 G90 G17 G40", "F3600"] + moves + ["M2", "%"]) + "\n"


def polygon(pts):
    moves = [f"G0 X{num(pts[0][0])} Y{num(pts[0][1])}"]
    moves += [f"G1 X{num(x)} Y{num(y)}" for x, y in pts[1:] + pts[:1]]
    return moves


def arc(x, y, i, j):
    """G3 (counter-clockwise) to (x, y) about the start point + (i, j)."""
    return f"G3 X{num(x)} Y{num(y)} I{num(i)} J{num(j)}"


def rest_to_rest_s(length, v=VMAX, a=math.hypot(AX, AY)):
    """Time of a move from rest to rest: trapezoid L/v + v/a, or triangle 2 sqrt(L/a)."""
    return length / v + v / a if length >= v * v / a else 2 * math.sqrt(length / a)


def arc_heq(rho):
    """h_eq on an arc of radius rho: the ring d_c wide swept from radius rho + R_T."""
    return DC * (rho + DC / 2) / (rho + RT)


class Part:
    def __init__(self, family, description, moves, perimeter, corners):
        self.family, self.description, self.moves = family, description, moves
        self.perimeter, self.corners = perimeter, corners
        self.rows = {}

    def expect(self, metric, **bound):
        """One row per metric (a TOML key is unique): the first, the family's
        own, is the stronger, and a later general bound on it is left out."""
        body = ", ".join(f"{k} = {v!r}" for k, v in bound.items())
        self.rows.setdefault(metric, f'"runs.four-arc.{metric}" = {{ {body} }}')


def tangent_loop(part, line_length, arcs):
    """A contour without corners: lines of total length line_length and arcs
    (radius, sweep in rad). The wheel centre runs its offset by R_T: exactly
    2 pi R_T longer, and the whole loop is one move at v_max."""
    offset = part.perimeter + 2 * math.pi * RT
    part.expect("summary.path_length_mm", value=offset + 2 * LEAD, abs=1e-5)
    # no faster than the loop at v_max, no slower than the trapezoid's
    # rest-to-rest time (with 0.1 s for the coarse period): one row, as a range
    lo = (offset + 2 * LEAD) / VMAX
    hi = rest_to_rest_s(offset) + 2 * rest_to_rest_s(LEAD) + 0.1
    part.expect("summary.cycle_time_s", value=(lo + hi) / 2, abs=(hi - lo) / 2)
    # the median h_eq is that of the kind of segment taking most of the loop
    arc_offset = sum((r + RT) * sweep for r, sweep in arcs)
    if line_length > 0.6 * offset:
        part.expect("summary.median_h_eq_on_edges_mm", value=DC, abs=1e-3)
    elif len({r for r, _ in arcs}) == 1 and arc_offset > 0.6 * offset:
        part.expect("summary.median_h_eq_on_edges_mm", value=arc_heq(arcs[0][0]), abs=1e-3)


def rectangle(rng):
    w, h = rng.uniform(100, 600), rng.uniform(80, 400)
    p = Part("rectangle", f"{w:.1f} x {h:.1f} mm rectangle", polygon([(0, 0), (w, 0), (w, h), (0, h)]),
             2 * (w + h), 4)
    p.expect("corners.1.phi_deg", value=45.0, abs=1e-7)  # a right angle: phi = 90 / 2
    p.expect("corners.1.d_mm", value=DC / math.sin(math.radians(45)), abs=1e-7)  # eq 2
    p.expect("summary.median_h_eq_on_edges_mm", value=DC, abs=1e-3)  # straight edges: exactly d_c deep
    return p


def chamfered(rng):
    w, h, c = rng.uniform(150, 600), rng.uniform(120, 400), rng.uniform(5, 30)
    pts = [(c, 0), (w - c, 0), (w, c), (w, h - c), (w - c, h), (c, h), (0, h - c), (0, c)]
    p = Part("chamfered", f"{w:.1f} x {h:.1f} mm with {c:.1f} mm chamfers", polygon(pts),
             2 * (w + h) - 8 * c + 4 * c * math.sqrt(2), 8)
    p.expect("corners.1.phi_deg", value=67.5, abs=1e-7)  # 135 deg interior angles
    p.expect("corners.1.d_mm", value=DC / math.sin(math.radians(67.5)), abs=1e-7)
    return p


def rounded(rng):
    w, h = rng.uniform(150, 600), rng.uniform(120, 400)
    r = rng.uniform(10, min(w, h) / 2 - 20)
    x, y = w / 2, h / 2
    moves = [f"G0 X0 Y{num(-y)}", f"G1 X{num(x - r)} Y{num(-y)}", arc(x, -y + r, 0, r), f"G1 X{num(x)} Y{num(y - r)}",
             arc(x - r, y, -r, 0), f"G1 X{num(-x + r)} Y{num(y)}", arc(-x, y - r, 0, -r),
             f"G1 X{num(-x)} Y{num(-y + r)}", arc(-x + r, -y, r, 0), "G1 X0 Y" + num(-y)]
    lines = 2 * (w - 2 * r) + 2 * (h - 2 * r)
    p = Part("rounded", f"{w:.1f} x {h:.1f} mm rectangle with R{r:.1f} corners", moves, lines + 2 * math.pi * r, 0)
    tangent_loop(p, lines, [(r, math.pi / 2)] * 4)
    return p


def racetrack(rng):
    r, length = rng.uniform(40, 200), rng.uniform(50, 500)
    x = length / 2
    moves = [f"G0 X{num(-x)} Y{num(-r)}", f"G1 X{num(x)} Y{num(-r)}", arc(x, r, 0, r), f"G1 X{num(-x)} Y{num(r)}",
             arc(-x, -r, 0, -r)]
    p = Part("racetrack", f"racetrack: {length:.1f} mm lines, R{r:.1f} ends", moves, 2 * length + 2 * math.pi * r, 0)
    tangent_loop(p, 2 * length, [(r, math.pi)] * 2)
    return p


def oval(rng):
    """A four-centre oval 2a x 2b: end arcs r1 about (+-(a - r1), 0), side arcs
    r2 = ((a - r1)^2 + b^2 - r1^2) / (2 (b - r1)) about (0, -+(r2 - b)),
    meeting where the line through the two centres cuts them."""
    b = rng.uniform(80, 250)
    a = b * rng.uniform(1.3, 2.0)
    r1 = b * rng.uniform(0.35, 0.7)
    r2 = ((a - r1) ** 2 + b * b - r1 * r1) / (2 * (b - r1))
    ex, sy = a - r1, b - r2  # end centre (ex, 0), top side centre (0, sy)
    dist = math.hypot(ex, -sy)
    tx, ty = r2 * ex / dist, sy + r2 * (-sy) / dist  # the tangent point in the first quadrant
    end_sweep = 2 * math.atan2(ty, tx - ex)
    side_sweep = 2 * math.atan2(tx, ty - sy)
    moves = [f"G0 X{num(a)} Y0", arc(tx, ty, -r1, 0), arc(-tx, ty, -tx, sy - ty), arc(-tx, -ty, -ex + tx, -ty),
             arc(tx, -ty, tx, -sy + ty), arc(a, 0, ex - tx, ty)]
    p = Part("oval", f"four-centre oval {2 * a:.1f} x {2 * b:.1f} mm: R{r1:.1f} ends, R{r2:.1f} sides", moves,
             2 * r1 * end_sweep + 2 * r2 * side_sweep, 0)
    tangent_loop(p, 0.0, [(r1, end_sweep)] * 2 + [(r2, side_sweep)] * 2)
    return p


def circle(rng):
    r = rng.uniform(60, 300)
    p = Part("circle", f"a {2 * r:.1f} mm disc", [f"G0 X{num(r)} Y0", arc(r, 0, -r, 0)], 2 * math.pi * r, 0)
    tangent_loop(p, 0.0, [(r, 2 * math.pi)])
    return p


MAKERS = {"rectangle": rectangle, "rounded": rounded, "chamfered": chamfered, "racetrack": racetrack,
          "oval": oval, "circle": circle}


def scenario(name, part, period, removal):
    # bounds every part meets: the centre path of a convex part encloses it
    part.expect("summary.convex_corners", value=part.corners, abs=0.5)
    part.expect("summary.fallback_corners", max=0)
    part.expect("summary.violations_speed", max=0)
    part.expect("summary.path_length_mm", min=part.perimeter)
    part.expect("summary.cycle_time_s", min=part.perimeter / VMAX)
    if removal:
        part.expect("summary.max_overcut_mm", max=1e-4)
        part.expect("summary.conservation_error_rel", max=1e-4)  # 1e-6 at 0.001 s; the period is coarse
    return f'''# Written by scripts/catalogue/generate.py: every expectation holds by construction.
name = "{name}"
description = "{part.description}"

[part]
program = "part.ngc"

[wheel]
radius_mm = {RT}

[process]
depth_mm = {DC}
glass_thickness_mm = 8.0

[machine]
v_max_mm_per_min = {VMAX_MM_MIN}
accel_x_mm_per_s2 = {AX}
accel_y_mm_per_s2 = {AY}
period_s = {period}

[planner]
strategies = ["four-arc"]
lead_in_mm = {LEAD}

[simulation]
removal = {"true" if removal else "false"}

[expect]
''' + "\n".join(part.rows.values()) + "\n"


def prepare(out):
    if os.path.lexists(out):
        if not os.path.isdir(out) or os.path.islink(out):
            sys.exit(f"generate.py: {out} exists and is not a folder")
        if os.listdir(out) and not os.path.isfile(os.path.join(out, MANIFEST)):
            sys.exit(f"generate.py: {out} is not empty and holds no {MANIFEST}: not a catalogue, left alone")
        shutil.rmtree(out)
    os.makedirs(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", help="the catalogue folder (new, empty or an earlier catalogue)")
    ap.add_argument("-n", "--parts", type=int, default=500, help="number of parts (default 500)")
    ap.add_argument("--seed", type=int, default=1, help="random seed: the same seed gives the same catalogue")
    ap.add_argument("--period", type=float, default=0.01, help="interpolation period period_s (default 0.01 s)")
    ap.add_argument("--no-removal", action="store_true", help="kinematics only (faster; no removal bounds)")
    args = ap.parse_args()
    if args.parts < 1 or not 0 < args.period <= 0.1:
        sys.exit("generate.py: -n must be at least 1 and --period in (0, 0.1]")
    prepare(args.out)
    rng = random.Random(args.seed)
    counts = dict.fromkeys(FAMILIES, 0)
    for i in range(args.parts):
        family = FAMILIES[i % len(FAMILIES)]
        part = MAKERS[family](rng)
        name = f"{family}-{i:05d}"
        folder = os.path.join(args.out, family, f"{counts[family] // 100:03d}", name)
        counts[family] += 1
        os.makedirs(folder)
        with open(os.path.join(folder, "part.ngc"), "w") as f:
            f.write(program(part.description, part.moves))
        with open(os.path.join(folder, "scenario.toml"), "w") as f:
            f.write(scenario(name, part, args.period, not args.no_removal))
    with open(os.path.join(args.out, MANIFEST), "w") as f:
        json.dump({"generator": "scripts/catalogue/generate.py", "parts": args.parts, "seed": args.seed,
                   "period_s": args.period, "removal": not args.no_removal, "families": counts}, f, indent=1)
        f.write("\n")
    print(f"wrote {args.parts} parts to {args.out}: " + ", ".join(f"{n} {k}" for k, n in counts.items()))


if __name__ == "__main__":
    main()
