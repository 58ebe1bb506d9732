# SPDX-License-Identifier: GPL-3.0-or-later
"""Bad input raises glassgrind.Error (a ValueError) with the library's message and place, never a crash."""
import pytest

import glassgrind


def test_an_unknown_key_names_itself_and_the_keys():
    with pytest.raises(glassgrind.Error, match="unknown parameter 'radius'.*wheel.radius_mm") as e:
        glassgrind.corner(29.3, radius=75)
    assert isinstance(e.value, ValueError)
    assert e.value.file is None and e.value.line == 0


def test_a_value_out_of_range_names_its_key():
    with pytest.raises(glassgrind.Error, match=r"period_s = -1 is out of range: must be > 0"):
        glassgrind.corner(29.3, period_s=-1)


def test_a_value_of_the_wrong_type_names_its_key():
    with pytest.raises(glassgrind.Error, match="radius_mm must be a number"):
        glassgrind.corner(29.3, radius_mm="big")
    with pytest.raises(glassgrind.Error, match="radius_mm must be a number"):
        glassgrind.corner(29.3, radius_mm=True)


def test_a_bad_choice_lists_the_choices(rectangle):
    with pytest.raises(glassgrind.Error, match="four-arc"):
        glassgrind.plan(rectangle, strategy="spiral")
    # corner() takes the numeric keys only, like `glassgrind corner`
    with pytest.raises(glassgrind.Error, match="unknown parameter 'strategy'"):
        glassgrind.corner(29.3, strategy="pivot")


def test_a_corner_out_of_range_is_refused():
    with pytest.raises(glassgrind.Error, match="phi"):
        glassgrind.corner(95.0)


def test_a_scenario_with_a_syntax_error_raises_with_its_place(tmp_path):
    f = tmp_path / "scenario.toml"
    f.write_text('name = "bad"\n[part]\nprogram = "part.ngc"\n[wheel]\nradius_mm = = 75\n')
    with pytest.raises(glassgrind.Error) as e:
        glassgrind.simulate(f)
    assert e.value.file == str(f) and e.value.line == 5 and e.value.column > 0
    assert str(e.value).startswith(f"{f}:5:{e.value.column}: ")


def test_a_scenario_key_out_of_range_raises_at_its_line(tmp_path):
    (tmp_path / "part.ngc").write_text("G90 G17\nG0 X0 Y0\nG1 X100 Y0 F1000\nG1 X100 Y100\nG1 X0 Y100\nG1 X0 Y0\nM2\n")
    f = tmp_path / "scenario.toml"
    f.write_text('name = "bad"\n[part]\nprogram = "part.ngc"\n[wheel]\nradius_mm = -75.0\n')
    with pytest.raises(glassgrind.Error, match="radius_mm") as e:
        glassgrind.plan(f)
    assert e.value.file == str(f) and e.value.line == 5


def test_a_bad_part_program_raises_at_its_line(tmp_path):
    part = tmp_path / "part.ngc"
    part.write_text("G90 G17\nG0 X0 Y0\nG1 X100 Y0 Q F1000\nM2\n")
    with pytest.raises(glassgrind.Error) as e:
        glassgrind.plan(part)
    assert e.value.file == str(part) and e.value.line == 3


def test_a_missing_file_is_refused(tmp_path):
    with pytest.raises(glassgrind.Error, match="missing.toml"):
        glassgrind.simulate(tmp_path / "missing.toml")
    with pytest.raises(glassgrind.Error, match="missing.ngc"):
        glassgrind.plan(tmp_path / "missing.ngc")


def test_a_folder_that_is_not_a_report_is_never_replaced(rectangle, tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("precious")
    with pytest.raises(glassgrind.Error, match="not"):
        glassgrind.simulate(rectangle, out=out)
    assert [p.name for p in out.iterdir()] == ["thesis.tex"]
    assert (out / "thesis.tex").read_text() == "precious"


def test_profiles_belong_to_a_part_program_not_a_scenario(rectangle):
    with pytest.raises(glassgrind.Error, match="names its profiles itself"):
        glassgrind.simulate(rectangle, machine="paper-section-4")


def test_an_unknown_strategy_name_of_a_run_is_refused(rectangle):
    sim = glassgrind.simulate(rectangle, strategy="four-arc", period_s=0.01)
    with pytest.raises(glassgrind.Error, match="no run of strategy 'pivot': this simulation ran four-arc"):
        sim.samples("pivot")
