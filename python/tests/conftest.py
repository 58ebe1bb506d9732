# SPDX-License-Identifier: GPL-3.0-or-later
"""Fixtures of the glassgrind module's tests.

CTest (python/CMakeLists.txt) runs them with PYTHONPATH at the built module,
GLASSGRIND_CLI naming the glassgrind binary and GLASSGRIND_SOURCE_DIR the
source tree; run by hand, from the source tree, they default to build/.
"""
import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("GLASSGRIND_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = pathlib.Path(os.environ.get("GLASSGRIND_CLI", SOURCE_DIR / "build" / "app" / "glassgrind"))
CURTAIN_WALL = SOURCE_DIR / "scenarios" / "curtain-wall" / "scenario.toml"
RECTANGLE = SOURCE_DIR / "scenarios" / "rectangle" / "scenario.toml"


@pytest.fixture(scope="session")
def cli():
    """The glassgrind command the module is compared with."""
    if not CLI.is_file():
        pytest.fail(f"no glassgrind binary at {CLI}: build it, or set GLASSGRIND_CLI")
    return CLI


@pytest.fixture(scope="session")
def curtain_wall():
    """The paper's curtain-wall scenario (three strategies)."""
    return CURTAIN_WALL


@pytest.fixture(scope="session")
def rectangle():
    """The 1000 x 600 mm rectangle scenario (three strategies)."""
    return RECTANGLE
