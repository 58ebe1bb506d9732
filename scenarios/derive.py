#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes the scenario folders whose parts and expectations follow from closed
forms: the paper's equations (re-derived here independently of the C++ code),
the trapezoidal time L/v + v/a, offset path lengths, and h_eq on arcs.

Run it from the repository root: python3 scenarios/derive.py
It rewrites scenarios/<name>/scenario.toml and the part program for every
scenario below (not curtain-wall, whose numbers come from docs/paper.md,
"Check values").
"""
import math
import os

RT, DC, VMAX, AX, AY = 75.0, 0.13, 60.0, 50.0, 50.0  # section 4, mm and s
LEAD = 5.0
ROOT = os.path.dirname(os.path.abspath(__file__))


def corner(phi_deg, rt=RT, dc=DC, vmax=VMAX, ax=AX, ay=AY):
    """Eqs 2, 4, 13, 14, 17, 20, 21 (with R_T, eq 22), 23 for one corner; where
    v_c1 < v_c2, theta1 solves eq 21 for v_trans = v_c1(theta1) by bisection."""
    phi = math.radians(phi_deg)
    d = dc / math.sin(phi)
    a = math.hypot(ax, ay)
    vc2 = phi_deg / 90 * vmax

    def radii(t1):
        big = (rt * (math.sin(t1) - math.cos(phi)) + (rt + d) * math.cos(t1 + phi)) / (
            math.sin(t1) - math.cos(phi) + math.cos(t1 + phi))
        small = (big * math.sin(t1) - (rt + d) * math.cos(phi)) / (math.sin(t1) - math.cos(phi))
        return big, small

    t1 = (vmax ** 2 - vc2 ** 2) / (2 * a * rt)
    big, small = radii(t1)
    vc1 = math.sqrt(min(ax, ay) * small)
    if vc1 < vc2:
        lo, hi = t1, math.pi / 2 - phi - 1e-9
        g = lambda t: (vmax ** 2 - min(ax, ay) * radii(t)[1]) / (2 * a * rt) - t
        for _ in range(200):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if g(mid) > 0 else (lo, mid)
        t1 = hi
        big, small = radii(t1)
        vc1 = math.sqrt(min(ax, ay) * small)
    if not (math.pi / 2 - phi - t1 > 0 and small > 0):
        raise ValueError(f"phi = {phi_deg}: no valid four-arc corner")
    return dict(phi_deg=phi_deg, d_mm=d, theta1_deg=math.degrees(t1),
                theta2_deg=90 - phi_deg - math.degrees(t1), R_mm=big, r_mm=small,
                v_c1_mm_per_min=vc1 * 60, v_c2_mm_per_min=vc2 * 60,
                v_trans_mm_per_min=min(vc1, vc2) * 60)


def rest_to_rest_s(length, v=VMAX, a=math.hypot(AX, AY)):
    """Time of a move from rest to rest: trapezoid L/v + v/a, or triangle 2 sqrt(L/a)."""
    return length / v + v / a if length >= v * v / a else 2 * math.sqrt(length / a)


def fmt(v):
    s = f"{v:.9f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def polygon_ngc(title, pts):
    lines = ["%", f"({title})", "G21 G90 G17 G40", "F3600", f"G0 X{fmt(pts[0][0])} Y{fmt(pts[0][1])}"]
    for p in pts[1:] + pts[:1]:
        lines.append(f"G1 X{fmt(p[0])} Y{fmt(p[1])}")
    return "\n".join(lines + ["M2", "%"]) + "\n"


def header(name, description, program, strategies=("four-arc",), vmax=3600.0, ax=AX, ay=AY, extra="",
           wheel_extra="", process_extra=""):
    strat = ", ".join(f'"{s}"' for s in strategies)
    return f'''# Written by scenarios/derive.py: the expectations follow from closed forms
# (see the comments); edit derive.py and run it again rather than this file.
name = "{name}"
description = "{description}"

[part]
program = "{program}"

[wheel]
radius_mm = {RT}
{wheel_extra}
[process]
depth_mm = {DC}
glass_thickness_mm = 12.0
{process_extra}
[machine]
v_max_mm_per_min = {vmax}
accel_x_mm_per_s2 = {ax}
accel_y_mm_per_s2 = {ay}
period_s = 0.001

[planner]
strategies = [{strat}]
aux_line_mm = 10.0
lead_in_mm = {LEAD}
{extra}
[expect]
'''


def corner_expect(strategy, idx, c, keys=("phi_deg", "d_mm", "theta1_deg", "theta2_deg", "R_mm", "r_mm",
                                          "v_c2_mm_per_min", "v_trans_mm_per_min")):
    tol = dict(phi_deg=1e-7, d_mm=1e-7, theta1_deg=1e-6, theta2_deg=1e-6, R_mm=1e-6, r_mm=1e-6,
               v_c1_mm_per_min=1e-5, v_c2_mm_per_min=1e-6, v_trans_mm_per_min=1e-5)
    return "".join(f'"runs.{strategy}.corners.{idx}.{k}" = {{ value = {c[k]!r}, abs = {tol[k]} }}\n' for k in keys)


def write(name, toml, files):
    d = os.path.join(ROOT, name)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "scenario.toml"), "w") as f:
        f.write(toml)
    for fname, text in files.items():
        with open(os.path.join(d, fname), "w") as f:
            f.write(text)


def rectangle_extend_time(w, h):
    """extend: stops at every P; the pieces between stops are straight: the
    offset rectangle (w + 2 R_T) x (h + 2 R_T), entered at the middle of a long side."""
    W, H = w + 2 * RT, h + 2 * RT
    pieces = [W / 2, H, W, H, W / 2]
    return sum(rest_to_rest_s(p) for p in pieces) + 2 * rest_to_rest_s(LEAD)


def main():
    # --- a 1000 x 600 mm rectangle: phi = 45 at four line-line corners --------
    w, h = 1000.0, 600.0
    c45 = corner(45.0)
    t = header("rectangle", "1000 x 600 mm rectangle, phi = 45 deg, all three strategies", "rectangle.ngc",
               ("four-arc", "pivot", "extend"))
    t += '"runs.four-arc.summary.convex_corners" = { value = 4, abs = 0.5 }\n'
    for i in range(1, 5):
        t += corner_expect("four-arc", i, c45)
    # pivot: offset path = perimeter + one full circle of R_T, plus lead-in and lead-out
    t += f'"runs.pivot.summary.path_length_mm" = {{ value = {2 * (w + h) + 2 * math.pi * RT + 2 * LEAD!r}, abs = 1e-6 }}\n'
    # extend: the offset lines meet at P, R_T beyond each end of each edge
    t += f'"runs.extend.summary.path_length_mm" = {{ value = {2 * (w + h) + 8 * RT + 2 * LEAD!r}, abs = 1e-6 }}\n'
    t += f'"runs.extend.summary.cycle_time_s" = {{ value = {rectangle_extend_time(w, h)!r}, abs = 0.002 }}\n'
    for s in ("four-arc", "pivot", "extend"):
        # a straight edge is ground exactly d_c deep; nothing is left, nothing gouged
        # 1e-4 mm = 0.1 um, ten times tighter than the 1 um the removal engine must meet
        t += f'"runs.{s}.summary.median_h_eq_on_edges_mm" = {{ value = {DC}, abs = 1e-4 }}\n'
        t += f'"runs.{s}.summary.max_undercut_mm" = {{ max = 0.001 }}\n'
        t += f'"runs.{s}.summary.max_overcut_mm" = {{ max = 1e-4 }}\n'
        t += f'"runs.{s}.summary.conservation_error_rel" = {{ max = 1e-6 }}\n'
        t += f'"runs.{s}.summary.max_angle_error_deg" = {{ max = 0.1 }}\n'
    t += '''
[[order]]
metric = "summary.tip_contact_length_mm"
increasing = ["four-arc", "pivot"]

# cycle time: the pivot keeps v_max around the corner; extend stops at each P
# after 2 R_T tan(45 deg) = 150 mm of extra travel; four-arc holds v_trans =
# 1800 mm/min over BC + CD = 2 r theta2 = 78.9 mm and decelerates to it: the
# slowest, the price of zero depth on the bisector
[[order]]
metric = "summary.cycle_time_s"
increasing = ["pivot", "extend", "four-arc"]
'''
    write("rectangle", t, {"rectangle.ngc": polygon_ngc("1000 x 600 mm rectangle", [(0, 0), (w, 0), (w, h), (0, h)])})

    # --- the same rectangle at three feeds: theta1 grows, v_trans follows eq 20 ----------
    for vmax in (2400.0, 3600.0, 4800.0):
        c = corner(45.0, vmax=vmax / 60)
        name = f"rectangle-vmax-{int(vmax)}"
        t = header(name, f"the rectangle at v_max = {vmax:.0f} mm/min: theta1 and v_trans follow eqs 20-21",
                   "../rectangle/rectangle.ngc", vmax=vmax, extra="\n[simulation]\nremoval = false\n")
        t += corner_expect("four-arc", 1, c)
        t += f'"runs.four-arc.corners.1.v_approach_mm_per_min" = {{ value = {vmax}, abs = 1e-9 }}\n'
        write(name, t, {})

    # --- a very sharp triangle: a right triangle with a 20 deg angle (phi = 10) -------
    L = 1000.0
    pts = [(0.0, 0.0), (L, 0.0), (L, L * math.tan(math.radians(20)))]
    t = header("triangle-sharp", "right triangle with a 20 deg tip (phi = 10, 45 and 35 deg)", "triangle.ngc",
               ("four-arc", "pivot"))
    t += '"runs.four-arc.summary.convex_corners" = { value = 3, abs = 0.5 }\n'
    t += '"runs.four-arc.summary.fallback_corners" = { max = 0 }\n'
    t += '"runs.four-arc.summary.max_overcut_mm" = { max = 1e-4 }\n'
    t += '"runs.four-arc.summary.max_angle_error_deg" = { max = 0.1 }\n'
    t += "".join(corner_expect_sorted("four-arc", pts, [10.0, 45.0, 35.0]))
    t += '\n[[order]]\nmetric = "summary.tip_contact_length_mm"\nincreasing = ["four-arc", "pivot"]\n'
    write("triangle-sharp", t, {"triangle.ngc": polygon_ngc("right triangle with a 20 deg tip", pts)})

    # --- a regular 20-gon: phi = 81 deg, where eq 21 has no valid arcs: the fallback ---
    n, rad = 20, 300.0
    pts = [(rad * math.cos(2 * math.pi * k / n), rad * math.sin(2 * math.pi * k / n)) for k in range(n)]
    phi = 90 - 180 / n
    room = 90 - phi
    theta1 = 0.5 * room  # fallback_theta1_fraction = 0.5
    # with theta1 fixed by the fallback: eqs 13, 14, 17, 23 and eq 19 for the approach speed
    phr, t1 = math.radians(phi), math.radians(theta1)
    d = DC / math.sin(phr)
    big = (RT * (math.sin(t1) - math.cos(phr)) + (RT + d) * math.cos(t1 + phr)) / (
        math.sin(t1) - math.cos(phr) + math.cos(t1 + phr))
    small = (big * math.sin(t1) - (RT + d) * math.cos(phr)) / (math.sin(t1) - math.cos(phr))
    vtrans = min(math.sqrt(min(AX, AY) * small), phi / 90 * VMAX)
    vapp = math.sqrt(vtrans ** 2 + 2 * math.hypot(AX, AY) * RT * t1)
    # extend stops at each P only R_T tan(9 deg) = 11.9 mm after A, less than the
    # 25.5 mm a stop from v_max needs: without look-ahead this cannot be planned
    t = header("polygon-blunt-fallback", "regular 20-gon: phi = 81 deg, beyond the paper's construction",
               "polygon20.ngc", ("four-arc", "extend"))
    t += f'"runs.four-arc.summary.fallback_corners" = {{ value = {n}, abs = 0.5 }}\n'
    t += f'"runs.four-arc.corners.1.theta1_deg" = {{ value = {theta1!r}, abs = 1e-9 }}\n'
    t += f'"runs.four-arc.corners.1.R_mm" = {{ value = {big!r}, abs = 1e-6 }}\n'
    t += f'"runs.four-arc.corners.1.r_mm" = {{ value = {small!r}, abs = 1e-6 }}\n'
    t += f'"runs.four-arc.corners.1.v_trans_mm_per_min" = {{ value = {vtrans * 60!r}, abs = 1e-5 }}\n'
    t += f'"runs.four-arc.corners.1.v_approach_mm_per_min" = {{ value = {vapp * 60!r}, abs = 1e-5 }}\n'
    t += '"runs.four-arc.summary.violations_speed" = { max = 0 }\n'
    t += '"runs.four-arc.summary.max_overcut_mm" = { max = 1e-4 }\n'
    t += '"runs.extend.summary.violations_speed" = { max = 0 }\n'
    t += '"runs.extend.summary.max_overcut_mm" = { max = 1e-4 }\n'
    write("polygon-blunt-fallback", t, {"polygon20.ngc": polygon_ngc("regular 20-gon, circumradius 300 mm", pts)})

    # --- v_c1 binds: slow axes, an obtuse triangle tip (phi = 65 deg) -----------------
    pts = [(0.0, 0.0), (600.0, 0.0), (300.0, 300.0 * math.tan(math.radians(25)))]
    cs = corner(65.0, ax=25.0, ay=25.0)
    assert cs["v_c1_mm_per_min"] < cs["v_c2_mm_per_min"] and cs["theta2_deg"] > 0
    t = header("slow-axes-vc1", "obtuse triangle (130 deg tip, phi = 65 deg) on 25 mm/s^2 axes: v_c1 < v_c2",
               "triangle-obtuse.ngc", ax=25.0, ay=25.0, extra="\n[simulation]\nremoval = false\n")
    # the path starts on the base: corner 1 is the base's end, corner 2 the 130 deg tip
    t += corner_expect("four-arc", 2, cs, keys=("phi_deg", "theta1_deg", "R_mm", "r_mm", "v_c1_mm_per_min",
                                                "v_c2_mm_per_min", "v_trans_mm_per_min"))
    t += '"runs.four-arc.corners.2.fallback" = { max = 0 }\n'
    write("slow-axes-vc1", t, {"triangle-obtuse.ngc": polygon_ngc("triangle with a 130 deg tip", pts)})

    # --- a full circle: no corners; h_eq on an arc is d_c scaled by the radii --------
    rc = 300.0
    L = 2 * math.pi * (rc + RT)
    t = header("circle", "a 600 mm disc: no corners", "circle.ngc", extra="")
    t += '"runs.four-arc.summary.convex_corners" = { value = 0, abs = 0.5 }\n'
    t += f'"runs.four-arc.summary.path_length_mm" = {{ value = {L + 2 * LEAD!r}, abs = 1e-6 }}\n'
    t += f'"runs.four-arc.summary.cycle_time_s" = {{ value = {rest_to_rest_s(L) + 2 * rest_to_rest_s(LEAD)!r}, abs = 0.002 }}\n'
    # the stock ring between rc and rc + d_c, swept by a centre on radius rc + R_T
    heq = DC * (rc + DC / 2) / (rc + RT)
    t += f'"runs.four-arc.summary.median_h_eq_on_edges_mm" = {{ value = {heq!r}, abs = 1e-4 }}\n'
    # a_e, the layer thickness measured normal to the part (along the rays
    # from the disc's centre), is the ring's width d_c, not its projection on
    # the normal through the wheel centre, d_c rc / (rc + R_T) = 0.1043 mm
    t += f'"runs.four-arc.summary.max_a_e_mm" = {{ value = {DC!r}, abs = 1e-4 }}\n'
    t += '"runs.four-arc.summary.max_undercut_mm" = { max = 0.001 }\n'
    circle = ["%", "(600 mm disc)", "G21 G90 G17", "G0 X300 Y0", "G3 X300 Y0 I-300 J0 F3600", "M2", "%"]
    write("circle", t, {"circle.ngc": "\n".join(circle) + "\n"})

    # --- the round shapes shops grind every day: tangent arcs and lines, no corners --------
    # The wheel centre runs on the part offset by R_T: each arc's radius grows
    # by R_T (a closed convex contour's offset is 2 pi R_T longer), and the
    # whole loop is one move at v_max (v^2 / (rho + R_T) stays below the
    # acceleration limits). h_eq on an arc of radius rho is d_c (rho + d_c/2) /
    # (rho + R_T); the median over the loop is that of the kind of segment that
    # takes more than half of its length.
    def round_shape(name, description, program, lines, contour_mm, median_heq):
        L = contour_mm + 2 * math.pi * RT
        t = header(name, description, program)
        t += '"runs.four-arc.summary.convex_corners" = { value = 0, abs = 0.5 }\n'
        t += f'"runs.four-arc.summary.path_length_mm" = {{ value = {L + 2 * LEAD!r}, abs = 1e-6 }}\n'
        t += f'"runs.four-arc.summary.cycle_time_s" = {{ value = {rest_to_rest_s(L) + 2 * rest_to_rest_s(LEAD)!r}, abs = 0.002 }}\n'
        t += f'"runs.four-arc.summary.median_h_eq_on_edges_mm" = {{ value = {median_heq!r}, abs = 1e-4 }}\n'
        t += f'"runs.four-arc.summary.max_a_e_mm" = {{ value = {DC!r}, abs = 1e-4 }}\n'
        # ground to size all round: the polygons of part and blank lie outside
        # their arcs, so no sliver between an arc and its chords is left
        t += '"runs.four-arc.summary.remaining_stock_mm2" = { max = 1e-6 }\n'
        t += '"runs.four-arc.summary.max_undercut_mm" = { max = 0.001 }\n'
        t += '"runs.four-arc.summary.max_overcut_mm" = { max = 1e-4 }\n'
        t += '"runs.four-arc.summary.conservation_error_rel" = { max = 1e-6 }\n'
        write(name, t, {program: "\n".join(["%", f"({description})", "G21 G90 G17"] + lines + ["M2", "%"]) + "\n"})

    def arc_heq(rho):
        return DC * (rho + DC / 2) / (rho + RT)

    # a racetrack 1200 x 500: two 700 mm lines and two R250 half circles (the
    # arcs take 2 pi 325 = 2042 mm of the 3442 mm loop)
    round_shape("racetrack", "a 1200 x 500 mm racetrack: 700 mm lines and R250 ends", "racetrack.ngc",
                ["G0 X-350 Y-250", "G1 X350 Y-250 F3600", "G3 X350 Y250 I0 J250", "G1 X-350 Y250",
                 "G3 X-350 Y-250 I0 J-250"], 2 * 700 + 2 * math.pi * 250, arc_heq(250.0))
    # a 1200 x 800 rectangle with R50 corners, a radius below R_T (the lines
    # take 3600 of the 3985 mm loop)
    rr = 50.0
    round_shape("rounded-rectangle-r50", "a 1200 x 800 mm rectangle with R50 corners, below R_T",
                "rounded.ngc",
                ["G0 X0 Y-400", "G1 X550 Y-400 F3600", "G3 X600 Y-350 I0 J50", "G1 X600 Y350",
                 "G3 X550 Y400 I-50 J0", "G1 X-550 Y400", "G3 X-600 Y350 I0 J-50", "G1 X-600 Y-350",
                 "G3 X-550 Y-400 I50 J0", "G1 X0 Y-400"],
                2 * (1100 + 700) + 2 * math.pi * rr, DC)
    # a four-centre oval 900 x 500: end arcs r1 = 150 about (+-300, 0), side
    # arcs r2 = ((a - r1)^2 + b^2 - r1^2) / (2 (b - r1)) = 650 about (0, -+400),
    # tangent at (+-390, +-120); the side arcs take 2 x 73.74 deg of 725 mm
    # radius, 1867 of the 2702 mm loop
    a_half, b_half, r1 = 450.0, 250.0, 150.0
    r2 = ((a_half - r1) ** 2 + b_half ** 2 - r1 ** 2) / (2 * (b_half - r1))
    end_sweep = 2 * math.atan2(0.8, 0.6)
    round_shape("oval-four-centre", "a four-centre oval 900 x 500 mm: R150 ends, R650 sides", "oval.ngc",
                ["G0 X450 Y0", "G3 X390 Y120 I-150 J0 F3600", "G3 X-390 Y120 I-390 J-520",
                 "G3 X-390 Y-120 I90 J-120", "G3 X390 Y-120 I390 J520", "G3 X450 Y0 I-90 J120"],
                2 * end_sweep * r1 + 2 * (math.pi - end_sweep) * r2, arc_heq(r2))

    # an ellipse 900 x 500 from a DXF ELLIPSE entity: the reader fits it with
    # tangent arcs; the offset loop is the ellipse's perimeter (a periodic
    # integrand: the trapezoid rule converges exponentially) plus 2 pi R_T
    n = 20000
    perimeter = sum(math.hypot(450 * math.sin(2 * math.pi * k / n), 250 * math.cos(2 * math.pi * k / n))
                    for k in range(n)) * 2 * math.pi / n
    L = perimeter + 2 * math.pi * RT
    t = header("ellipse-dxf", "a 900 x 500 mm ellipse from a DXF ELLIPSE entity", "ellipse.dxf")
    t += '"runs.four-arc.summary.convex_corners" = { value = 0, abs = 0.5 }\n'
    # the fit's arcs stay within its tolerance of the ellipse: the length to 0.01 mm
    t += f'"runs.four-arc.summary.path_length_mm" = {{ value = {L + 2 * LEAD!r}, abs = 0.01 }}\n'
    t += f'"runs.four-arc.summary.max_a_e_mm" = {{ value = {DC!r}, abs = 1e-3 }}\n'
    t += '"runs.four-arc.summary.remaining_stock_mm2" = { max = 1e-6 }\n'
    t += '"runs.four-arc.summary.max_undercut_mm" = { max = 0.001 }\n'
    t += '"runs.four-arc.summary.max_overcut_mm" = { max = 1e-4 }\n'
    t += '"runs.four-arc.summary.conservation_error_rel" = { max = 1e-6 }\n'
    ellipse = ["0", "SECTION", "2", "HEADER", "9", "$INSUNITS", "70", "4", "0", "ENDSEC",
               "0", "SECTION", "2", "ENTITIES",
               "0", "ELLIPSE", "8", "0", "10", "0", "20", "0", "30", "0", "11", "450", "21", "0", "31", "0",
               "40", fmt(250 / 450), "41", "0", "42", fmt(2 * math.pi), "0", "ENDSEC", "0", "EOF"]
    write("ellipse-dxf", t, {"ellipse.dxf": "\n".join(ellipse) + "\n"})

    # --- line-arc corners: a D shape; arc-arc corners: a lens ---------------------------
    rd = 400.0
    dshape = ["%", "(D shape: a half disc of radius 400 mm on its diameter)", "G21 G90 G17", "G0 X-400 Y0",
              "G1 X400 Y0 F3600", "G3 X-400 Y0 I-400 J0", "M2", "%"]
    t = header("d-shape-line-arc", "half disc: two line-arc corners with phi = 45 deg (eq 28)", "dshape.ngc",
               ("four-arc", "pivot"))
    t += '"runs.four-arc.summary.convex_corners" = { value = 2, abs = 0.5 }\n'
    for i in (1, 2):
        t += corner_expect("four-arc", i, c45)
    t += '"runs.four-arc.summary.max_overcut_mm" = { max = 1e-4 }\n'
    t += '"runs.four-arc.summary.max_undercut_mm" = { max = 0.001 }\n'
    t += '\n[[order]]\nmetric = "summary.tip_contact_length_mm"\nincreasing = ["four-arc", "pivot"]\n'
    write("d-shape-line-arc", t, {"dshape.ngc": "\n".join(dshape) + "\n"})

    chord, rl = 800.0, 600.0
    alpha = math.degrees(math.asin(chord / 2 / rl))  # tangent angle of each arc to the chord at a tip
    sag_centre = math.sqrt(rl ** 2 - (chord / 2) ** 2)
    cl = corner(alpha)
    lens = ["%", "(lens: two arcs of radius 600 mm on an 800 mm chord)", "G21 G90 G17", "G0 X-400 Y0",
            f"G3 X400 Y0 I400 J{fmt(sag_centre)} F3600", f"G3 X-400 Y0 I-400 J{fmt(-sag_centre)}", "M2", "%"]
    t = header("lens-arc-arc", f"lens: two arc-arc corners with phi = {alpha:.4f} deg", "lens.ngc")
    t += '"runs.four-arc.summary.convex_corners" = { value = 2, abs = 0.5 }\n'
    for i in (1, 2):
        t += corner_expect("four-arc", i, cl)
    t += '"runs.four-arc.summary.max_overcut_mm" = { max = 1e-4 }\n'
    write("lens-arc-arc", t, {"lens.ngc": "\n".join(lens) + "\n"})

    # --- a concave notch the wheel fits, and a twin where it does not ------------------
    def notch(width):
        x0, x1 = 500 - width / 2, 500 + width / 2
        return [(0, 0), (1000, 0), (1000, 600), (x1, 600), (x1, 400), (x0, 400), (x0, 600), (0, 600)]
    t = header("notch-fits", "rectangle with a 200 mm wide notch: the 150 mm wheel fits", "notch.ngc")
    t += '"runs.four-arc.summary.convex_corners" = { value = 6, abs = 0.5 }\n'
    t += '"runs.four-arc.summary.max_overcut_mm" = { max = 1e-4 }\n'
    t += '"runs.four-arc.summary.violations_speed" = { max = 0 }\n'
    write("notch-fits", t, {"notch.ngc": polygon_ngc("notch 200 mm wide, 200 deep", notch(200.0))})
    t = header("notch-too-narrow", "the notch at 100 mm: narrower than the 150 mm wheel", "notch.ngc")
    t += 'error = "does not fit"\n'
    write("notch-too-narrow", t, {"notch.ngc": polygon_ngc("notch 100 mm wide, 200 deep", notch(100.0))})

    # --- short moves: chamfers shorter than the deceleration they need -----------------
    cw, ch, cc = 800.0, 500.0, 3.0
    pts = [(cc, 0), (cw - cc, 0), (cw, cc), (cw, ch - cc), (cw - cc, ch), (cc, ch), (0, ch - cc), (0, cc)]
    t = header("chamfer-short-moves", "800 x 500 mm with 3 mm chamfers: moves shorter than a stop from v_max",
               "chamfer.ngc", ("extend", "four-arc"))
    # extend stops at each P: the offset lines of a chamfer meet 75 tan(22.5 deg) beyond each end
    reach = RT * math.tan(math.radians(22.5))
    cl_ = cc * math.sqrt(2)
    W, H = cw - 2 * cc + 2 * reach, ch - 2 * cc + 2 * reach
    pieces = [W / 2, cl_ + 2 * reach, H, cl_ + 2 * reach, W, cl_ + 2 * reach, H, cl_ + 2 * reach, W / 2]
    t += f'"runs.extend.summary.cycle_time_s" = {{ value = {sum(rest_to_rest_s(p) for p in pieces) + 2 * rest_to_rest_s(LEAD)!r}, abs = 0.002 }}\n'
    t += '"runs.extend.summary.violations_speed" = { max = 0 }\n'
    t += '"runs.four-arc.summary.convex_corners" = { value = 8, abs = 0.5 }\n'
    t += corner_expect("four-arc", 1, corner(67.5))
    t += '"runs.four-arc.summary.max_overcut_mm" = { max = 1e-4 }\n'
    write("chamfer-short-moves", t, {"chamfer.ngc": polygon_ngc("800 x 500 with 3 mm chamfers", pts)})

    # --- the rectangle as a DXF drawing: the same numbers as the .ngc -------------------
    t = header("rectangle-dxf", "the 1000 x 600 mm rectangle read from a DXF of LINE entities", "rectangle.dxf",
               extra="\n[simulation]\nremoval = false\n")
    for i in range(1, 5):
        t += corner_expect("four-arc", i, c45)
    t += f'"runs.four-arc.summary.path_length_mm" = {{ value = {path_length_four_arc_rectangle(w, h, c45)!r}, abs = 1e-6 }}\n'
    write("rectangle-dxf", t, {"rectangle.dxf": dxf_lines([(0, 0), (w, 0), (w, h), (0, h)])})

    servo_scenarios()
    process_scenarios()
    contour_scenarios()


def trapezoid_s(length, v0, v1, v=VMAX, a=math.hypot(AX, AY)):
    """Time of a move from v0 to v1 that reaches the cruise speed v: L/v plus
    what the two ramps lose against cruising, (v - v0)^2/(2av) + (v - v1)^2/(2av)."""
    assert length >= (2 * v * v - v0 * v0 - v1 * v1) / (2 * a)
    return length / v + (v - v0) ** 2 / (2 * a * v) + (v - v1) ** 2 / (2 * a * v)


def contour_scenarios():
    """Several contours (issue 15 part 2). The wheel centre runs the hole's
    inward offset and the part's outward offset; each contour is planned from
    rest to rest with its 5 mm lead-in and lead-out (triangles, 2 sqrt(L/a)),
    and a rapid from rest to rest joins them. Removal off: the engines grind
    the outer contour only so far (docs/design.md, "Several contours")."""
    extra = "\n[simulation]\nremoval = false\n"
    lead_t = rest_to_rest_s(LEAD)
    # countertop 1200 x 600 with R50 corners, sink 500 x 400 with R100 corners,
    # both from tests/data/gcode/corpus/countertop-sink.ngc
    with open(os.path.join(ROOT, "..", "tests", "data", "gcode", "corpus", "countertop-sink.ngc")) as f:
        program = f.read()
    hole_path = 2 * 300 + 2 * 200 + 2 * math.pi * (100 - RT)   # the hole's perimeter less 2 pi R_T
    outer_path = 2 * 1100 + 2 * 500 + 2 * math.pi * (50 + RT)   # the perimeter plus 2 pi R_T
    # holes first: the sink's lead-out ends 5 mm below its top offset line
    # (y = 500 - R_T - 5) at x = 600, the outer lead-in starts 5 mm above the
    # top offset line (y = 600 + R_T + 5)
    rapid = (600 + RT + LEAD) - (500 - RT - LEAD)
    v_arc = math.sqrt(min(AX, AY) * (100 - RT))  # centripetal limit on the hole's R25 arcs
    quarter = math.pi / 2 * (100 - RT)
    hole_t = (2 * lead_t + trapezoid_s(150, 0, v_arc) + trapezoid_s(150, v_arc, 0)
              + trapezoid_s(200, v_arc, v_arc) * 2 + trapezoid_s(300, v_arc, v_arc) + 4 * quarter / v_arc)
    outer_t = 2 * lead_t + rest_to_rest_s(outer_path)
    total_t = hole_t + outer_t + rest_to_rest_s(rapid)
    t = header("countertop-sink", "a 1200 x 600 mm R50 countertop with a 500 x 400 mm R100 sink cut-out",
               "countertop-sink.ngc", strategies=("pivot",), extra=extra)
    t += f'''"runs.pivot.contours.count" = {{ value = 2, abs = 0.5 }}
"runs.pivot.contours.list.1.program_index" = {{ value = 1, abs = 0.5 }}
"runs.pivot.contours.list.1.path_length_mm" = {{ value = {hole_path + 2 * LEAD!r}, abs = 1e-6 }}
"runs.pivot.contours.list.2.path_length_mm" = {{ value = {outer_path + 2 * LEAD!r}, abs = 1e-6 }}
"runs.pivot.contours.list.1.time_s" = {{ value = {hole_t!r}, abs = 1e-6 }}
"runs.pivot.contours.list.2.time_s" = {{ value = {outer_t!r}, abs = 1e-6 }}
"runs.pivot.summary.path_length_mm" = {{ value = {hole_path + outer_path + 4 * LEAD + rapid!r}, abs = 1e-6 }}
"runs.pivot.summary.cycle_time_s" = {{ value = {total_t!r}, abs = 0.002 }}
"runs.pivot.summary.convex_corners" = {{ value = 0, abs = 0.5 }}
'''
    write("countertop-sink", t, {"countertop-sink.ngc": program})

    # two parts on one sheet: a 600 x 400 panel and a sloped panel, pivot
    with open(os.path.join(ROOT, "..", "tests", "data", "gcode", "corpus", "two-parts-one-sheet.ngc")) as f:
        program = f.read()
    slope = math.hypot(500, 100)
    p1 = 2 * (600 + 400) + 2 * math.pi * RT
    p2 = 400 + slope + 500 + 500 + 2 * math.pi * RT
    # part 1 is left 5 mm above its top offset line at x = 300; part 2's
    # lead-in starts R_T + 5 from the middle of its sloped edge, along its normal
    n = (-100 / slope, 500 / slope)
    start2 = (1150 + (RT + LEAD) * n[0], 450 + (RT + LEAD) * n[1])
    rapid = math.hypot(start2[0] - 300, start2[1] - (400 + RT + LEAD))
    total_t = 4 * lead_t + rest_to_rest_s(p1) + rest_to_rest_s(p2) + rest_to_rest_s(rapid)
    t = header("two-parts", "two parts on one sheet: a 600 x 400 mm panel and a sloped 500 mm panel, pivot",
               "two-parts-one-sheet.ngc", strategies=("pivot",), extra=extra)
    t += f'''"runs.pivot.contours.count" = {{ value = 2, abs = 0.5 }}
"runs.pivot.contours.list.1.path_length_mm" = {{ value = {p1 + 2 * LEAD!r}, abs = 1e-6 }}
"runs.pivot.contours.list.2.path_length_mm" = {{ value = {p2 + 2 * LEAD!r}, abs = 1e-6 }}
"runs.pivot.contours.list.1.convex_corners" = {{ value = 4, abs = 0.5 }}
"runs.pivot.contours.list.2.convex_corners" = {{ value = 4, abs = 0.5 }}
"runs.pivot.summary.path_length_mm" = {{ value = {p1 + p2 + 4 * LEAD + rapid!r}, abs = 1e-6 }}
"runs.pivot.summary.cycle_time_s" = {{ value = {total_t!r}, abs = 0.002 }}
"runs.pivot.summary.convex_corners" = {{ value = 8, abs = 0.5 }}
'''
    write("two-parts", t, {"two-parts-one-sheet.ngc": program})


def servo_table(kv, vff=0.0, removal=False):
    return (f"\n[simulation]\nremoval = {'true' if removal else 'false'}\n\n"
            f"[servo]\nkv_per_s = {kv}\nvelocity_feedforward = {vff}\n")


def servo_scenarios():
    """The servo's closed forms (issue 16): a first-order axis of gain K_v
    follows a circle of radius rho at speed v with the gain 1/sqrt(1 +
    (omega/K_v)^2), omega = v/rho, so the wheel centre runs on a circle smaller
    by rho (1 - 1/sqrt(1 + (omega/K_v)^2)) (ISO 230-4 circular test); with full
    velocity feedforward the loss vanishes. On a line at v it lags v/K_v along
    the line and stays on it (contour error 0). The medians over the edge
    samples are the steady state, free of the corner and lead-in transients."""
    kv, v = 30.0, VMAX
    rho = 300.0 + RT  # the 600 mm disc's wheel-centre circle
    loss = rho * (1 - 1 / math.sqrt(1 + (v / rho / kv) ** 2))
    t = header("servo-circle", f"the 600 mm disc on first-order axes, K_v = {kv:g} 1/s: the circle shrinks",
               "../circle/circle.ngc", extra=servo_table(kv))
    t += f"# rho (1 - 1/sqrt(1 + (v/(rho K_v))^2)) with rho = {rho:g} mm, v = {v:g} mm/s\n"
    t += f'"runs.four-arc.summary.median_contour_error_on_edges_mm" = {{ value = {loss!r}, rel = 0.01 }}\n'
    t += f'"runs.four-arc.summary.median_following_error_on_edges_mm" = {{ value = {v / kv / math.sqrt(1 + (v / rho / kv) ** 2)!r}, rel = 0.01 }}\n'
    write("servo-circle", t, {})

    t = header("servo-circle-feedforward", "the disc with full velocity feedforward: no radius loss",
               "../circle/circle.ngc", extra=servo_table(kv, 1.0))
    t += f"# k_fv = 1 cancels the lag: what is left is the command's chord error, (v T_s)^2 / (8 rho) = {(v * 1e-3) ** 2 / (8 * rho):.2e} mm\n"
    t += '"runs.four-arc.summary.median_contour_error_on_edges_mm" = { value = 0.0, abs = 1e-4 }\n'
    t += '"runs.four-arc.summary.median_following_error_on_edges_mm" = { max = 1e-4 }\n'
    write("servo-circle-feedforward", t, {})

    t = header("servo-line", f"the 1000 x 600 rectangle on first-order axes, K_v = {kv:g} 1/s: the lag on the edges",
               "../rectangle/rectangle.ngc", extra=servo_table(kv))
    t += f"# v / K_v along the line, and on the line\n"
    t += f'"runs.four-arc.summary.median_following_error_on_edges_mm" = {{ value = {v / kv!r}, rel = 0.01 }}\n'
    t += '"runs.four-arc.summary.median_contour_error_on_edges_mm" = { value = 0.0, abs = 1e-4 }\n'
    write("servo-line", t, {})

    # the curtain wall (its part: ../curtain-wall/panel.ngc) under the servo,
    # without removal: the tips' overcut is geometry of the actual path. The
    # pivot runs R_T about each tip at v_max, so it cuts in by the circle's
    # loss on R_T at every tip; the four arcs touch the tip at A and E, where
    # the line meets arc R at up to v_max, so they cut in by more than half
    # and at most the loss on R (R = 76.616 and 77.839 mm, docs/paper.md);
    # extend runs straight lines to P and stops there: nothing.
    def circle_loss(rho, gain):
        return rho * (1 - 1 / math.sqrt(1 + (v / rho / gain) ** 2))

    order = ('\n# which strategies keep the tips: extend (none cut), then the four arcs, then the pivot\n'
             '[[order]]\nmetric = "summary.max_tip_overcut_mm"\nincreasing = ["extend", "four-arc", "pivot"]\n')
    for gain in (30.0, 60.0):
        name = f"curtain-wall-servo-kv{int(gain)}"
        t = header(name, f"the curtain wall on first-order axes, K_v = {gain:g} 1/s, no feedforward: tip overcut",
                   "../curtain-wall/panel.ngc", ("four-arc", "pivot", "extend"), extra=servo_table(gain))
        t += f'"runs.pivot.summary.max_tip_overcut_mm" = {{ value = {circle_loss(RT, gain)!r}, rel = 0.01 }}\n'
        lo, hi = 0.5 * circle_loss(77.839, gain), circle_loss(76.616, gain)
        t += f"# four-arc: between {lo:.6g} and {hi:.6g} mm (half the loss on R = 77.839, the loss on R = 76.616)\n"
        t += f'"runs.four-arc.summary.max_tip_overcut_mm" = {{ value = {(lo + hi) / 2!r}, abs = {(hi - lo) / 2!r} }}\n'
        t += '"runs.extend.summary.max_tip_overcut_mm" = { max = 1e-6 }\n'
        t += f'"runs.pivot.summary.median_following_error_on_edges_mm" = {{ value = {v / gain!r}, rel = 0.01 }}\n'
        write(name, t + order, {})

    # the pivot pass again, ground by the removal engine on the actual path:
    # its tip overcut is the circle's loss on R_T as above, now measured on
    # the ground shape, the stock it leaves on the concave 700 mm arcs is the
    # loss on their wheel-centre radius 625 mm, and removed + remaining =
    # initial holds. (One strategy: the engine costs ~17 s of CPU a pass on
    # the lagging path, and the suite stays within a minute.)
    name = "curtain-wall-servo-kv30-removal"
    t = header(name, "the curtain wall's pivot pass on first-order axes, K_v = 30 1/s, ground by the removal engine",
               "../curtain-wall/panel.ngc", ("pivot",), extra=servo_table(kv, removal=True))
    t += f'"runs.pivot.summary.max_tip_overcut_mm" = {{ value = {circle_loss(RT, kv)!r}, rel = 0.01 }}\n'
    t += f"# rho (1 - 1/sqrt(1 + (v/(rho K_v))^2)) with rho = 700 - R_T = 625 mm\n"
    t += f'"runs.pivot.summary.max_undercut_mm" = {{ value = {circle_loss(700.0 - RT, kv)!r}, rel = 0.01 }}\n'
    t += '"runs.pivot.summary.conservation_error_rel" = { max = 1e-6 }\n'
    write(name, t, {})

    t = header("curtain-wall-servo-feedforward", "the curtain wall, K_v = 30 1/s with full velocity feedforward",
               "../curtain-wall/panel.ngc", ("four-arc", "pivot", "extend"), extra=servo_table(kv, 1.0))
    t += "# k_fv = 1 cancels the lag: what is left is below the chords' sagitta (v T_s)^2 / (8 R_T)\n"
    for strat in ("four-arc", "pivot", "extend"):
        t += f'"runs.{strat}.summary.max_tip_overcut_mm" = {{ max = {(v * 1e-3) ** 2 / (8 * RT)!r} }}\n'
    write("curtain-wall-servo-feedforward", t, {})


def process_scenarios():
    """The grinding-process quantities (issue 18), re-derived here from their
    definitions (Malkin & Guo; Rowe; docs/process.md): on a straight edge in a
    steady cut the specific removal rate is Q'w = a_e v_w with a_e = d_c and
    v_w = v; h_eq = Q'w / v_s; l_g = sqrt(a_e d_s); P = u Q'w b (J/mm^3 times
    mm^3/s is W); F_t = P / v_s; F_n = (F_n / F_t) F_t. On an arc the contact
    point moves over the work at v rho / (rho + R_T) (convex, the centre path
    has radius rho + R_T) or v rho / (rho - R_T) (concave)."""
    v, vs, b, u, ratio = VMAX, 30.0, 12.0, 40.0, 2.0
    wheel = f"speed_m_per_s = {vs}\n"
    proc = f"specific_energy_j_per_mm3 = {u}\nforce_ratio = {ratio}\n"
    q_w = DC * v                        # mm^2/s
    h_eq_um = q_w / (vs * 1e3) * 1e3    # mm^2/s over mm/s, in um
    l_g = math.sqrt(DC * 2 * RT)
    power = u * q_w * b                 # W
    f_t = power / vs                    # N
    t = header("process-straight-edge",
               "the rectangle at v = 60 mm/s, v_s = 30 m/s, u = 40 J/mm^3, F_n/F_t = 2: the process closed forms",
               "../rectangle/rectangle.ngc", wheel_extra=wheel, process_extra=proc)
    t += f"# Q'w = a_e v = {q_w:g} mm^2/s, h_eq = Q'w / v_s = {h_eq_um:g} um, l_g = sqrt(a_e d_s) = {l_g:.4f} mm,\n"
    t += f"# P = u Q'w b = {power:g} W, F_t = P / v_s = {f_t:g} N, F_n = {ratio:g} F_t = {ratio * f_t:g} N (each to 0.5 %)\n"
    for key, val in (("median_v_w_on_edges_mm_per_s", v), ("median_q_w_on_edges_mm2_per_s", q_w),
                     ("median_chip_thickness_eq_on_edges_um", h_eq_um),
                     ("median_contact_length_on_edges_mm", l_g), ("median_power_on_edges_w", power),
                     ("median_tangential_force_on_edges_n", f_t),
                     ("median_normal_force_on_edges_n", ratio * f_t)):
        t += f'"runs.four-arc.summary.{key}" = {{ value = {val!r}, rel = 0.005 }}\n'
    write("process-straight-edge", t, {})

    # convex: the 600 mm disc, rho = 300 mm
    rho = 300.0
    t = header("process-convex-arc", "the 600 mm disc: the contact point moves at v rho / (rho + R_T)",
               "../circle/circle.ngc", wheel_extra=wheel, process_extra=proc)
    t += f"# v rho / (rho + R_T) = {v * rho / (rho + RT):g} mm/s with rho = {rho:g} mm, against v = {v:g} mm/s of the centre\n"
    t += f'"runs.four-arc.summary.median_v_w_on_edges_mm_per_s" = {{ value = {v * rho / (rho + RT)!r}, rel = 1e-4 }}\n'
    # Q'w = the stock ring's area rate: d_c (rho + d_c/2) / (rho + R_T) per mm of centre path
    t += f'"runs.four-arc.summary.median_q_w_on_edges_mm2_per_s" = {{ value = {v * DC * (rho + DC / 2) / (rho + RT)!r}, rel = 1e-3 }}\n'
    write("process-convex-arc", t, {})

    # concave: a square of 800 mm chords whose four sides are concave arcs of
    # radius 700 mm (sagitta 125.5 mm); the sides take all the edge length
    rho = 700.0
    half = 400.0
    sag_centre = math.sqrt(rho ** 2 - half ** 2)  # centre distance from the chord
    sides = [((-half, -half), (half, -half), (half, -half - sag_centre)),
             ((half, -half), (half, half), (half + sag_centre, half)),
             ((half, half), (-half, half), (-half, half + sag_centre)),
             ((-half, half), (-half, -half), (-half - sag_centre, -half))]
    # the tips: each side leaves its chord at asin(half / rho) into the part
    phi = (90.0 - 2 * math.degrees(math.asin(half / rho))) / 2
    lines = ["%", "(four concave sides of radius 700 mm on 800 mm chords)", "G21 G90 G17 G40", "F3600",
             f"G0 X{fmt(-half)} Y{fmt(-half)}"]
    # the wheel centre turns away from the centres of the arcs:
    # the centre path has radius rho - R_T; the sides are clockwise about their centres
    pts = [(-half, -half), (half, -half), (half, half), (-half, half)]
    centres = [(0.0, -half - sag_centre), (half + sag_centre, 0.0), (0.0, half + sag_centre), (-half - sag_centre, 0.0)]
    for k in range(4):
        a, e, c = pts[k], pts[(k + 1) % 4], centres[k]
        lines.append(f"G2 X{fmt(e[0])} Y{fmt(e[1])} I{fmt(c[0] - a[0])} J{fmt(c[1] - a[1])}")
    lines += ["M2", "%"]
    t = header("process-concave-arc", f"four concave R700 sides (tips phi = {phi:.3f} deg): v_w = v rho / (rho - R_T)",
               "concave.ngc", wheel_extra=wheel, process_extra=proc)
    t += f"# v rho / (rho - R_T) = {v * rho / (rho - RT):g} mm/s with rho = {rho:g} mm, against v = {v:g} mm/s of the centre\n"
    t += f'"runs.four-arc.summary.median_v_w_on_edges_mm_per_s" = {{ value = {v * rho / (rho - RT)!r}, rel = 1e-4 }}\n'
    # the removed area per mm of centre path: d_c rho / (rho - R_T) less the ring's curvature term
    t += f'"runs.four-arc.summary.median_q_w_on_edges_mm2_per_s" = {{ value = {v * DC * (rho - DC / 2) / (rho - RT)!r}, rel = 1e-3 }}\n'
    t += '"runs.four-arc.summary.convex_corners" = { value = 4, abs = 0.5 }\n'
    write("process-concave-arc", t, {"concave.ngc": "\n".join(lines) + "\n"})

    # the curtain wall with the model on and a chipping threshold of 300 N
    # (the edges' F_n is 249.6 N on the lines): the per-corner load figures
    t = header("curtain-wall-process",
               "the curtain wall with the process model: per-corner normal force and its jump, three strategies",
               "../curtain-wall/panel.ngc", ("four-arc", "pivot", "extend"), wheel_extra=wheel,
               process_extra=proc + "chipping_normal_force_n = 300.0\n")
    # the concave R700 side arcs are 53 % of the edge length, so the median on
    # the edges is theirs: F_n = ratio u b Q'w / v_s with Q'w = v d_c (rho - d_c/2) / (rho - R_T)
    rho = 700.0
    f_n_arc = ratio * u * b * v * DC * (rho - DC / 2) / (rho - RT) / vs
    t += f"# F_n on the concave R700 arcs: {f_n_arc:.2f} N (on the 1300 mm lines {ratio * f_t:g} N)\n"
    for strat in ("four-arc", "pivot", "extend"):
        t += f'"runs.{strat}.summary.median_normal_force_on_edges_n" = {{ value = {f_n_arc!r}, rel = 0.005 }}\n'
        # the finding: no corner loads the wheel beyond the adjacent edges' steady F_n
        # (the wheel leaves the incoming edge's stock before A and re-engages the outgoing edge)
        t += f'"runs.{strat}.summary.max_corner_normal_force_jump_n" = {{ max = 0.0 }}\n'
        t += f'"runs.{strat}.summary.chipping_cycles" = {{ max = 0 }}\n'
    write("curtain-wall-process", t, {})


def path_length_four_arc_rectangle(w, h, c):
    """Edges offset by R_T, plus at each corner 2 R theta1 + 2 r theta2, plus lead-in and -out."""
    t1, t2 = math.radians(c["theta1_deg"]), math.radians(c["theta2_deg"])
    return 2 * (w + h) + 4 * (2 * c["R_mm"] * t1 + 2 * c["r_mm"] * t2) + 2 * LEAD


def corner_expect_sorted(strategy, pts, phis):
    """The triangle's corners in path order: the path starts at the middle of
    the longest edge; the first corner met is that edge's end."""
    n = len(pts)
    lengths = [math.dist(pts[i], pts[(i + 1) % n]) for i in range(n)]
    first = max(range(n), key=lambda i: (lengths[i], -i))
    out = []
    for k in range(n):
        vertex = (first + 1 + k) % n
        out.append(corner_expect(strategy, k + 1, corner(phis[vertex])))
    return out


def dxf_lines(pts):
    body = ["0", "SECTION", "2", "HEADER", "9", "$INSUNITS", "70", "4", "0", "ENDSEC",
            "0", "SECTION", "2", "ENTITIES"]
    n = len(pts)
    for i in range(n):
        a, b = pts[i], pts[(i + 1) % n]
        body += ["0", "LINE", "8", "0", "10", fmt(a[0]), "20", fmt(a[1]), "30", "0",
                 "11", fmt(b[0]), "21", fmt(b[1]), "31", "0"]
    body += ["0", "ENDSEC", "0", "EOF"]
    return "\n".join(body) + "\n"


if __name__ == "__main__":
    main()
