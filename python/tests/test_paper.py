# SPDX-License-Identifier: GPL-3.0-or-later
"""The paper's section 4 numbers through the module (docs/paper.md, "Check values")."""
import json
import math
import os
import subprocess

import pytest

import glassgrind

# within 0.6 of a unit of the tables' last digit (they are rounded to it)
# phi (deg), theta1 (deg), theta2 (deg), R (mm), r (mm), v_c2 (mm/min):
# docs/paper.md, "Check values" (the first table and "More digits")
ROWS = [
    (29.3, 17.3857, 43.3143, 76.61646, 74.56155, 1172.0),
    (58.6, 11.2024, 20.1976, 77.83862, 73.55502, 2344.0),
]
# the points A-E in the corner's local frame, docs/paper.md ("The points in the local frame")
POINTS = {
    29.3: {"A": (0, 75), "B": (-22.89324, 71.49976), "C": (-65.63685, 36.83368), "D": (-72.95628, -17.71152),
           "E": (-64.01631, -39.07572)},
    58.6: {"A": (0, 75), "B": (-15.12217, 73.51693), "C": (-39.15507, 64.14631), "D": (-58.47485, 47.05435),
           "E": (-66.70623, 34.28234)},
}
# the paper's printed values (theta1, R, r, v_trans), which its own equations miss slightly (Errata, item 5)
PRINTED = {29.3: (17.39, 76.616, 74.562, 1160), 58.6: (11.20, 77.841, 73.553, 2300)}


@pytest.mark.parametrize("phi, theta1, theta2, big_r, small_r, v_c2", ROWS)
def test_corner_reproduces_the_check_values(phi, theta1, theta2, big_r, small_r, v_c2):
    c = glassgrind.corner(phi)
    # eq 2 exactly
    assert c["d_mm"] == pytest.approx(0.13 / math.sin(math.radians(phi)), rel=1e-15)
    assert c["theta1_deg"] == pytest.approx(theta1, abs=6e-5)
    assert c["theta2_deg"] == pytest.approx(theta2, abs=6e-5)
    assert c["R_mm"] == pytest.approx(big_r, abs=6e-6)
    assert c["r_mm"] == pytest.approx(small_r, abs=6e-6)
    # eq 20: v_c2 = phi/90 * v_max, and v_trans = v_c2 (v_c1 does not bind)
    assert c["v_c2_mm_per_min"] == pytest.approx(v_c2, rel=1e-12)
    assert c["v_trans_mm_per_min"] == c["v_c2_mm_per_min"]
    assert c["v_c1_mm_per_min"] > c["v_c2_mm_per_min"]
    # the arcs turn the path by pi - 2 phi: 2 theta1 + 2 theta2
    assert 2 * c["theta1_deg"] + 2 * c["theta2_deg"] == pytest.approx(180 - 2 * phi, abs=1e-10)
    for name, (x, y) in POINTS[phi].items():
        assert c["points"][name] == pytest.approx([x, y], abs=6e-6), name
    # the tip clearance at C, |C - Q| - R_T, is the lift d
    assert math.hypot(*c["points"]["C"]) - 75 == pytest.approx(c["d_mm"], abs=1e-12)
    assert not c["fallback"]


@pytest.mark.parametrize("phi", [29.3, 58.6])
def test_corner_is_within_the_papers_printed_values(phi):
    theta1, big_r, small_r, v_trans = PRINTED[phi]
    c = glassgrind.corner(phi)
    assert abs(c["theta1_deg"] - theta1) <= 0.01
    assert abs(c["R_mm"] - big_r) <= 0.01
    assert abs(c["r_mm"] - small_r) <= 0.01
    assert abs(c["v_trans_mm_per_min"] - v_trans) / v_trans <= 0.02


@pytest.mark.parametrize("phi", ["29.3", "58.6"])
def test_corner_equals_the_commands_json(cli, phi):
    out = subprocess.run([str(cli), "corner", "--phi", phi, "--json", "--wheel-radius-mm", "100"],
                         check=True, capture_output=True, text=True).stdout
    assert glassgrind.corner(float(phi), radius_mm=100) == json.loads(out)


def test_a_key_with_its_table_is_the_same_key():
    assert glassgrind.corner(29.3, **{"wheel.radius_mm": 100.0}) == glassgrind.corner(29.3, radius_mm=100)
    # d = d_c / sin(phi) does not depend on R_T (eq 2); R does
    a, b = glassgrind.corner(29.3), glassgrind.corner(29.3, radius_mm=100)
    assert a["d_mm"] == b["d_mm"] and b["R_mm"] > a["R_mm"] + 20


def test_plan_of_the_curtain_wall_has_the_papers_corners(curtain_wall):
    p = glassgrind.plan(curtain_wall)
    convex = [c for c in p["corners"] if c["convexity"] == "convex"]
    assert [round(c["phi_deg"], 6) for c in convex] == [29.3, 58.6, 29.3, 29.3, 58.6, 29.3]
    for c in convex:
        row = ROWS[0] if abs(c["phi_deg"] - 29.3) < 1e-6 else ROWS[1]
        assert c["strategy"] == "four-arc"
        assert c["theta1_deg"] == pytest.approx(row[1], abs=6e-5)
        assert c["R_mm"] == pytest.approx(row[3], abs=6e-6)
        assert c["v_trans_mm_per_min"] == pytest.approx(row[5], rel=1e-12)


def test_plan_equals_the_commands_json(cli, curtain_wall):
    out = subprocess.run([str(cli), "plan", str(curtain_wall), "--json", "--strategy", "pivot", "--period-s",
                          "0.002"], check=True, capture_output=True, text=True).stdout
    p = glassgrind.plan(curtain_wall, strategy="pivot", period_s=0.002)
    assert p == json.loads(out)
    assert {c["strategy"] for c in p["corners"] if c["convexity"] == "convex"} == {"pivot"}
    assert p["params"]["machine"]["period_s"] == 0.002


def test_the_readmes_python_lines_run_and_say_what_they_show(curtain_wall):
    readme = (curtain_wall.parents[2] / "README.md").read_text()
    section = readme.split("## Python\n", 1)[1]
    code = section.split("```python\n", 1)[1].split("```", 1)[0]
    assert len(code.strip().splitlines()) < 10
    scope = {}
    cwd = os.getcwd()
    os.chdir(curtain_wall.parents[2])
    try:
        exec(compile(code, "README.md", "exec"), scope)
    finally:
        os.chdir(cwd)
    assert scope["sim"].report["runs"]["pivot"]["summary"]["cycle_time_s"] == pytest.approx(104.2, abs=0.05)
    assert scope["h_eq"].base is scope["sim"]
