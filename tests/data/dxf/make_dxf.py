#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes the hand-made ASCII DXF test drawings of tests/planner/test_dxf.cpp.

Minimal files: a HEADER with $ACADVER and $INSUNITS where it matters, an
ENTITIES section and EOF. Run it from this folder; the .dxf files are checked
in, so this only documents (and can regenerate) them.
"""
import math

def pairs(*items):
    out = []
    for code, value in items:
        out.append(f"{code:>3}\n{value}\n")
    return "".join(out)

def header(insunits=None, acadver="AC1015"):
    items = [(0, "SECTION"), (2, "HEADER"), (9, "$ACADVER"), (1, acadver)]
    if insunits is not None:
        items += [(9, "$INSUNITS"), (70, insunits)]
    items += [(0, "ENDSEC")]
    return pairs(*items)

def entities(*ents):
    return pairs((0, "SECTION"), (2, "ENTITIES")) + "".join(ents) + pairs((0, "ENDSEC"))

EOF_ = pairs((0, "EOF"))

_handle = [0x100]
def handle():
    _handle[0] += 1
    return f"{_handle[0]:X}"

def line(a, b, layer="PART"):
    return pairs((0, "LINE"), (5, handle()), (8, layer), (10, a[0]), (20, a[1]), (30, 0.0),
                 (11, b[0]), (21, b[1]), (31, 0.0))

def arc(c, r, a1, a2, layer="PART", extrusion=None):
    items = [(0, "ARC"), (5, handle()), (8, layer), (10, c[0]), (20, c[1]), (30, 0.0), (40, r)]
    if extrusion:
        items += [(210, extrusion[0]), (220, extrusion[1]), (230, extrusion[2])]
    items += [(50, a1), (51, a2)]
    return pairs(*items)

def circle(c, r, layer="PART"):
    return pairs((0, "CIRCLE"), (5, handle()), (8, layer), (10, c[0]), (20, c[1]), (30, 0.0), (40, r))

def lwpolyline(vertices, closed=False, layer="PART", declared=None):
    items = [(0, "LWPOLYLINE"), (5, handle()), (8, layer), (90, declared or len(vertices)),
             (70, 1 if closed else 0)]
    for v in vertices:
        items += [(10, v[0]), (20, v[1])]
        if len(v) > 2 and v[2] != 0:
            items += [(42, v[2])]
    return pairs(*items)

def polyline(vertices, closed=False, layer="PART"):
    s = pairs((0, "POLYLINE"), (8, layer), (66, 1), (10, 0.0), (20, 0.0), (30, 0.0),
              (70, 1 if closed else 0))
    for v in vertices:
        items = [(0, "VERTEX"), (8, layer), (10, v[0]), (20, v[1]), (30, 0.0)]
        if len(v) > 2 and v[2] != 0:
            items += [(42, v[2])]
        s += pairs(*items)
    return s + pairs((0, "SEQEND"), (8, layer))

def spline(degree, knots, controls, weights=None, layer="PART"):
    items = [(0, "SPLINE"), (5, handle()), (8, layer), (210, 0.0), (220, 0.0), (230, 1.0),
             (70, 8 if weights is None else 12), (71, degree), (72, len(knots)),
             (73, len(controls)), (74, 0)]
    items += [(40, k) for k in knots]
    if weights is not None:
        items += [(41, w) for w in weights]
    for c in controls:
        items += [(10, c[0]), (20, c[1]), (30, 0.0)]
    return pairs(*items)

def text(p, s, layer="NOTES"):
    return pairs((0, "TEXT"), (5, handle()), (8, layer), (10, p[0]), (20, p[1]), (30, 0.0),
                 (40, 5.0), (1, s))

def insert(name, p, layer="PART"):
    return pairs((0, "INSERT"), (5, handle()), (8, layer), (2, name), (10, p[0]), (20, p[1]), (30, 0.0))

def hatch(layer="PART"):
    return pairs((0, "HATCH"), (5, handle()), (8, layer), (10, 0.0), (20, 0.0), (30, 0.0),
                 (2, "SOLID"), (70, 1), (71, 0), (91, 0), (75, 0), (76, 1), (98, 0))

def write(name, text_):
    with open(name, "w", newline="\n") as f:
        f.write(text_)

def rect(w, h, layer="PART"):
    # out of order and partly reversed, as drawings come
    return [line((w, 0), (w, h), layer), line((0, 0), (w, 0), layer), line((0, h), (0, 0), layer),
            line((0, h), (w, h), layer)]

write("rectangle_lines.dxf", header(4) + entities(*rect(1000, 600)) + EOF_)

# a D-shaped part: LINE bottom, mirrored (extrusion -Z) ARC on the right, a
# bulged LWPOLYLINE on top with a concave 90° notch, LINE on the left
write("arcs_bulge.dxf", header(4) + entities(
    line((0, 0), (200, 0)),
    arc((-200, 50), 50, 90, 270, extrusion=(0, 0, -1)),
    lwpolyline([(200, 100), (130, 100, -math.tan(math.radians(90) / 4)), (70, 100), (0, 100)]),
    line((0, 100), (0, 0))) + EOF_)

write("circle.dxf", header(4) + entities(circle((300, 300), 250)) + EOF_)

# the twin of tests/data/gcode/spline_corner.ngc: a clamped cubic B-spline edge
write("spline_corner.dxf", header(4) + entities(
    line((0, 0), (100, 0)),
    spline(3, [0, 0, 0, 0, 1, 1, 1, 1], [(100, 0), (130, 30), (130, 70), (100, 100)]),
    line((100, 100), (0, 100)),
    line((0, 0), (0, 100))) + EOF_)

# a quarter disc whose arc is an exact rational quadratic NURBS, plus a
# two-span cubic on a second drawing
w = math.sqrt(0.5)
write("nurbs_quarter.dxf", header(4) + entities(
    line((0, 0), (100, 0)),
    spline(2, [0, 0, 0, 1, 1, 1], [(100, 0), (100, 100), (0, 100)], weights=[1, w, 1]),
    line((0, 100), (0, 0))) + EOF_)
write("spline_spans.dxf", header(4) + entities(
    line((0, 0), (300, 0)),
    spline(3, [0, 0, 0, 0, 1, 2, 3, 3, 3, 3],
           [(300, 0), (340, 40), (260, 80), (340, 120), (260, 160), (300, 200)]),
    line((300, 200), (0, 200)),
    line((0, 200), (0, 0))) + EOF_)

# old-style R12 POLYLINE with VERTEX bulges: a 100 x 50 slot with round ends
write("polyline_slot.dxf", header(None, "AC1009") + entities(
    polyline([(0, 0), (100, 0, 1.0), (100, 50), (0, 50, 1.0)], closed=True)) + EOF_)

# the same rectangle in inches
write("inches.dxf", header(1) + entities(*rect(10, 6)) + EOF_)

# no $INSUNITS at all
write("no_units.dxf", pairs((0, "SECTION"), (2, "HEADER"), (9, "$ACADVER"), (1, "AC1015"),
                            (0, "ENDSEC")) + entities(*rect(100, 50)) + EOF_)

# open chain: the left edge stops 0.5 mm short of the origin
write("open_chain.dxf", header(4) + entities(
    line((0, 0), (100, 0)), line((100, 0), (100, 50)), line((100, 50), (0, 50)),
    line((0, 50), (0, 0.5))) + EOF_)

# outer rectangle with a round hole: two loops
write("two_loops.dxf", header(4) + entities(*rect(400, 300), circle((200, 150), 50)) + EOF_)

# entities the reader ignores
write("unknown_entities.dxf", header(4) + entities(
    *rect(100, 50), text((10, 10), "glass 12 mm"), insert("LOGO", (50, 25)), hatch()) + EOF_)

# two layers: the part and an open construction line
write("layers.dxf", header(4) + entities(
    *rect(100, 50, layer="Part"), line((-20, 25), (120, 25), layer="CONSTRUCTION")) + EOF_)

# three edges meet at one point: the chaining is ambiguous
write("branch.dxf", header(4) + entities(
    *rect(100, 50), line((100, 50), (150, 80))) + EOF_)

# damaged: a polyline declaring more vertices than it has
write("bad_count.dxf", header(4) + entities(
    lwpolyline([(0, 0), (10, 0), (10, 10)], closed=True, declared=1000000)) + EOF_)

# a coordinate that is not a number
bad = header(4) + entities(*rect(100, 50)) + EOF_
write("bad_number.dxf", bad.replace("\n100\n", "\n1.0.0\n", 1))

# cut off in the middle of an entity
full = header(4) + entities(*rect(100, 50)) + EOF_
write("truncated.dxf", full[: full.index("LINE", full.index("LINE", full.index("LINE") + 1) + 1) + 30])

# an arc standing up out of the XY plane
write("off_plane.dxf", header(4) + entities(
    line((0, 0), (100, 0)), arc((50, 0), 50, 0, 180, extrusion=(1, 0, 0))) + EOF_)

def ellipse(c, major, ratio, t0=0.0, t1=2 * math.pi, layer="PART", extrusion=None):
    items = [(0, "ELLIPSE"), (5, handle()), (8, layer), (10, c[0]), (20, c[1]), (30, 0.0),
             (11, major[0]), (21, major[1]), (31, 0.0)]
    if extrusion:
        items += [(210, extrusion[0]), (220, extrusion[1]), (230, extrusion[2])]
    items += [(40, ratio), (41, t0), (42, t1)]
    return pairs(*items)

# a full ellipse 200 x 100, its major axis turned by 30°
write("ellipse.dxf", header(4) + entities(
    ellipse((50, 20), (100 * math.cos(math.radians(30)), 100 * math.sin(math.radians(30))), 0.5)) + EOF_)

# header only
write("no_entities.dxf", header(4) + EOF_)

write("garbage.dxf", "this is not a drawing\njust some text\n")
write("empty.dxf", "")
