# The install, package and completion tests (label "install";
# docs/packaging.md). Each works in its own folder under build/install-tests.
# SPDX-License-Identifier: GPL-3.0-or-later
set(scratch "${PROJECT_BINARY_DIR}/install-tests")

add_test(NAME install.consumer
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.sh" "${CMAKE_COMMAND}" "${PROJECT_BINARY_DIR}"
    "${scratch}/consumer" "${CMAKE_CURRENT_SOURCE_DIR}/consumer" "${PROJECT_VERSION}" "${CMAKE_CXX_COMPILER}"
    "${CMAKE_INSTALL_LIBDIR}" "${CMAKE_GENERATOR}")
list(JOIN GLASSGRIND_DEV_DEPENDS " " dev_depends)
add_test(NAME install.package
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_package.sh" "${CMAKE_CPACK_COMMAND}" "${PROJECT_BINARY_DIR}"
    "${scratch}/package" "${PROJECT_VERSION}" "${PROJECT_SOURCE_DIR}" "${dev_depends}"
    "${CMAKE_INSTALL_LIBDIR}")
add_test(NAME install.completion
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test_completion.sh"
    "${PROJECT_BINARY_DIR}/packaging/glassgrind.bash" "$<TARGET_FILE:glassgrind>")
set_tests_properties(install.consumer install.package install.completion PROPERTIES LABELS install)
# about a minute each on two idle cores; the limit leaves room for a loaded machine
set_tests_properties(install.consumer install.package PROPERTIES TIMEOUT 1500)
