# libFuzzer targets (GLASSGRIND_FUZZ=ON, clang only): fuzz_gcode, fuzz_dxf,
# fuzz_scenario. Run them with scripts/fuzz.sh; see tests/fuzz/README.md.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GLASSGRIND_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()

set(GLASSGRIND_FUZZ_SANITIZERS "address,undefined" CACHE STRING
  "Sanitizers for the fuzz targets and the libraries they link")
set(fuzz_flags -fsanitize=fuzzer-no-link,${GLASSGRIND_FUZZ_SANITIZERS}
  -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

# The code under test is instrumented too: geometry and planner (and, compiled
# straight into fuzz_scenario, the scenario loader and toml++ header-only).
foreach(lib glassgrind_geometry glassgrind_planner)
  target_compile_options(${lib} PRIVATE ${fuzz_flags})
endforeach()

function(glassgrind_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${fuzz_flags})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${GLASSGRIND_FUZZ_SANITIZERS})
  target_link_libraries(${name} PRIVATE glassgrind::warnings)
endfunction()

glassgrind_fuzz_target(fuzz_gcode fuzz_gcode.cpp)
target_link_libraries(fuzz_gcode PRIVATE glassgrind::planner)

glassgrind_fuzz_target(fuzz_dxf fuzz_dxf.cpp)
target_link_libraries(fuzz_dxf PRIVATE glassgrind::planner)

# The app library links sim, removal and render; only the scenario loader is
# needed, so it is compiled in directly. removal's headers give EngineKind.
glassgrind_fuzz_target(fuzz_scenario fuzz_scenario.cpp "${PROJECT_SOURCE_DIR}/app/src/scenario.cpp")
target_include_directories(fuzz_scenario PRIVATE
  "${PROJECT_SOURCE_DIR}/app/include" "${PROJECT_SOURCE_DIR}/removal/include")
get_target_property(toml_includes tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(fuzz_scenario SYSTEM PRIVATE ${toml_includes})
target_compile_definitions(fuzz_scenario PRIVATE TOML_HEADER_ONLY=1)
target_link_libraries(fuzz_scenario PRIVATE glassgrind::planner)

add_custom_target(fuzz_all DEPENDS fuzz_gcode fuzz_dxf fuzz_scenario)
