# SPDX-License-Identifier: GPL-3.0-or-later
"""simulate() against the command's report.json, and the per-cycle arrays."""
import gc
import json
import subprocess

import numpy as np
import pytest

import glassgrind


def without_timing(report):
    """report.json less what two runs of the same input may differ in (wall-clock seconds)."""
    report = dict(report)
    report.pop("timing")
    return report


def without_files(report):
    """report.json less the runs' files entries, which only a written folder has."""
    report = json.loads(json.dumps(report))
    for run in report["runs"].values():
        run.pop("files")
    return report


@pytest.fixture(scope="module")
def cli_report(cli, curtain_wall, tmp_path_factory):
    """report.json of `glassgrind simulate` on the curtain wall (no pages: the report is the same)."""
    out = tmp_path_factory.mktemp("cli") / "report"
    subprocess.run([str(cli), "simulate", str(curtain_wall), "-o", str(out), "--no-pages", "--quiet"], capture_output=True, check=True)
    return json.loads((out / "report.json").read_text())


@pytest.fixture(scope="module")
def sim(curtain_wall):
    """The curtain wall through the module, in memory."""
    return glassgrind.simulate(curtain_wall)


def test_the_report_equals_the_commands_report_json(sim, cli_report):
    assert sim.strategies == ["four-arc", "pivot", "extend"]
    report = sim.report
    assert "files" not in report["runs"]["four-arc"]
    assert without_timing(report) == without_files(without_timing(cli_report))
    # the figures the README quotes: cycle time pivot < extend < four-arc
    times = {name: report["runs"][name]["summary"]["cycle_time_s"] for name in sim.strategies}
    assert times["pivot"] < times["extend"] < times["four-arc"]
    assert all(row["pass"] for row in report["expectations"])


def test_a_folder_written_by_the_module_has_the_commands_report_json(curtain_wall, cli_report, tmp_path):
    out = tmp_path / "report"
    written = glassgrind.simulate(curtain_wall, out=out, pages=False)
    assert written.out == out
    on_disk = json.loads((out / "report.json").read_text())
    assert written.report == on_disk
    assert without_timing(on_disk) == without_timing(cli_report)
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [f"{kind}{suffix}.csv.zst" for kind in ("samples", "deviation") for suffix in ("", "-pivot", "-extend")]
        + ["wheel.ngc", "wheel-pivot.ngc", "wheel-extend.ngc", "report.json", "report.html"])



def test_out_replaces_its_own_previous_report(rectangle, tmp_path):
    out = tmp_path / "report"
    first = glassgrind.simulate(rectangle, out=out, pages=False, strategy="four-arc", period_s=0.01, samples="none")
    assert not (out / "samples.csv.zst").exists()
    second = glassgrind.simulate(rectangle, out=out, pages=False, strategy="four-arc", period_s=0.02)
    assert (out / "samples.csv.zst").exists()
    assert first.report["runs"]["four-arc"]["path"]["params"]["machine"]["period_s"] == 0.01
    assert json.loads((out / "report.json").read_text()) == second.report


def test_the_samples_are_views_of_the_run_with_the_report_s_dtypes(sim):
    report = sim.report
    for name in sim.strategies:
        s = sim.samples(name)
        n = len(s["t_s"])
        assert n > 1000
        for column, a in s.items():
            assert a.shape == (n,), column
            assert a.dtype == (np.int32 if column in ("move", "corner_index", "phase_index", "nearest_tip")
                               else np.float64), column
            # no copy: the array views the Simulation's memory, which it keeps alive
            assert not a.flags.owndata and a.base is sim, column
            assert not a.flags.writeable, column
        # a second call views the same memory
        assert np.shares_memory(s["t_s"], sim.samples(name)["t_s"])
        # a metric column is a field of the per-cycle structs: strided, in the same buffer as the others
        assert s["h_eq_mm"].strides[0] > 8 and np.may_share_memory(s["h_eq_mm"], s["removed_area_mm2"])
        assert n == report["runs"][name]["summary"]["samples"]


def test_the_arrays_hold_the_closed_forms_and_the_reports_figures(sim):
    report = sim.report
    period_s = report["runs"]["four-arc"]["path"]["params"]["machine"]["period_s"]
    for name in sim.strategies:
        s = sim.samples(name)
        # one sample per interpolation period, and the last at the end of the path
        steps = np.diff(s["t_s"])
        assert np.allclose(steps[:-1], period_s, rtol=0, atol=1e-9) and 0 < steps[-1] <= period_s
        # (t_s is held to 1 µs at T_s = 1 ms, docs/report-schema.md)
        assert s["t_s"][-1] == pytest.approx(report["runs"][name]["summary"]["cycle_time_s"], abs=1e-6)
        # on the straight edges a cycle cuts the layer d_c: h_eq = d_c (the median
        # holds it to 1.5e-8 mm; the lead-in, the corners and the 700 mm arcs differ)
        moves = report["runs"][name]["path"]["moves"]
        line_edge = np.array([m["role"] == "edge" and m["segment"]["kind"] == "line" for m in moves])
        cutting = line_edge[s["move"]] & (s["h_eq_mm"] > 0)
        assert np.median(s["h_eq_mm"][cutting]) == pytest.approx(0.13, abs=1e-7)
        # the removed area adds up to the report's (the arrays are rounded to 1e-12 mm2 a cycle)
        removed = report["runs"][name]["summary"]["removed_mm2"]
        assert s["removed_area_mm2"].sum() == pytest.approx(removed, rel=1e-9)
        # the per-corner figures of the report are those of the corner's samples
        corners = report["runs"][name]["corners"]  # keyed by the 1-based number
        assert sorted(corners, key=int) == [str(k) for k in range(1, 7)]
        for corner in corners.values():
            if corner["convexity"] != "convex":
                continue
            mine = s["corner_index"] == corner["id"] - 1
            assert s["h_eq_mm"][mine].max() == pytest.approx(corner["removal"]["max_h_eq_mm"], abs=1e-9)
        assert set(np.unique(s["phase_index"])) <= set(range(len(glassgrind.PHASES)))
    d = sim.deviation()
    assert len(d["s_mm"]) > 100 and np.all(np.diff(d["s_mm"]) > 0)
    assert d["overcut_mm"].max() == pytest.approx(report["runs"]["four-arc"]["summary"]["max_deviation_overcut_mm"],
                                                  abs=1e-9)


def test_the_arrays_outlive_the_name_of_their_simulation(rectangle):
    s = glassgrind.simulate(rectangle, strategy="four-arc", period_s=0.01).samples()
    t = s["t_s"]
    gc.collect()
    assert t[10] == pytest.approx(0.1, abs=1e-12) and t.base.strategies == ["four-arc"]


def test_a_part_on_profiles_runs_like_the_command(cli, rectangle, tmp_path):
    part = rectangle.parent / "rectangle.ngc"
    out = tmp_path / "cli"
    subprocess.run([str(cli), "simulate", str(part), "--machine", "paper-section-4", "--wheel", "wheel-r100",
                    "--strategy", "extend", "--period-s", "0.005", "-o", str(out), "--no-pages", "--quiet"], capture_output=True,
                   check=True)
    sim = glassgrind.simulate(part, machine="paper-section-4", wheel="wheel-r100", strategy="extend", period_s=0.005)
    assert sim.strategies == ["extend"]
    assert sim.report["runs"]["extend"]["path"]["params"]["wheel"]["radius_mm"] == 100
    assert without_timing(sim.report) == without_files(without_timing(json.loads((out / "report.json").read_text())))
