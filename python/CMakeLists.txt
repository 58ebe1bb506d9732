# The Python module `glassgrind` (pybind11): plan(), corner() and simulate()
# on the library's own entry points, the per-cycle samples as numpy arrays
# viewing the run's vectors (docs/python.md).
# SPDX-License-Identifier: GPL-3.0-or-later

# Debian's interpreter, whose python3-numpy, python3-pytest and
# python3-matplotlib the tests and the example use: a python3 earlier on PATH
# (pyenv, a venv) may have none of them.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the glassgrind module is built for and tested with")
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.6 CONFIG REQUIRED)

# The module lands alone in build/python/ so that PYTHONPATH=build/python
# imports it.
# NO_EXTRAS: no link-time optimisation of the module alone (the libraries
# are built without it; LTO would only slow the link).
pybind11_add_module(glassgrind_python MODULE NO_EXTRAS src/module.cpp src/convert.cpp)
set_target_properties(glassgrind_python PROPERTIES
  OUTPUT_NAME glassgrind
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(glassgrind_python PRIVATE glassgrind::app glassgrind::warnings)

if(GLASSGRIND_TESTS)
  # The pytest suite: the paper's numbers, a simulation against the CLI's
  # report.json, the arrays and the errors. No .pytest_cache, no __pycache__:
  # the source tree stays clean.
  add_test(NAME python.pytest
    COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  set_tests_properties(python.pytest PROPERTIES
    LABELS python
    TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;GLASSGRIND_CLI=$<TARGET_FILE:glassgrind>;GLASSGRIND_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  # The example, once, into the build tree (it replaces only its own PNG of
  # the previous run).
  add_test(NAME python.example.corner_h_eq
    COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/corner_h_eq.py"
      -o "${CMAKE_CURRENT_BINARY_DIR}/corner_h_eq.png")
  set_tests_properties(python.example.corner_h_eq PROPERTIES
    LABELS python
    TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endif()
