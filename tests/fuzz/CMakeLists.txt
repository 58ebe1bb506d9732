# libFuzzer targets (GLASSGRIND_FUZZ=ON, clang only): fuzz_gcode, fuzz_dxf,
# fuzz_scenario, fuzz_report, fuzz_discovery. Run them with scripts/fuzz.sh;
# see tests/fuzz/README.md.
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

# The app library links sim, removal and render; only the scenario loader (and
# read_file, which it calls, in files.cpp) is needed, so it is compiled in
# directly. removal's headers give EngineKind.
set(app_src "${PROJECT_SOURCE_DIR}/app/src")
get_target_property(toml_includes tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
foreach(name fuzz_scenario fuzz_discovery)
  glassgrind_fuzz_target(${name} ${name}.cpp "${app_src}/scenario.cpp" "${app_src}/files.cpp")
  target_include_directories(${name} PRIVATE
    "${PROJECT_SOURCE_DIR}/app/include" "${PROJECT_SOURCE_DIR}/removal/include")
  target_include_directories(${name} SYSTEM PRIVATE ${toml_includes})
  target_compile_definitions(${name} PRIVATE TOML_HEADER_ONLY=1)
  target_link_libraries(${name} PRIVATE glassgrind::planner)
endforeach()

# The report reader (report.cpp and its table codec samples_io.cpp, with
# read_file from files.cpp) is compiled in and instrumented with nlohmann-json;
# sim and removal (uninstrumented) give the types it fills and the names it
# writes; zstd (uninstrumented) decompresses the tables.
glassgrind_fuzz_target(fuzz_report fuzz_report.cpp "${app_src}/report.cpp" "${app_src}/samples_io.cpp"
  "${app_src}/files.cpp")
target_include_directories(fuzz_report PRIVATE "${PROJECT_SOURCE_DIR}/app/include")
target_link_libraries(fuzz_report PRIVATE glassgrind::sim nlohmann_json::nlohmann_json ${GLASSGRIND_ZSTD})

add_custom_target(fuzz_all DEPENDS fuzz_gcode fuzz_dxf fuzz_scenario fuzz_report fuzz_discovery)
