# bench/bench_<module>[_<topic>].cpp links glassgrind::<module>.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^bench_([a-z]+).*$" "\\1" module ${name})
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE glassgrind::${module} benchmark::benchmark glassgrind::warnings)
  target_compile_definitions(${name} PRIVATE GLASSGRIND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The shapes benchmark's smoke run (bench_app_shapes --quick, ~10 s): it must
# exit 0 (no engine exception, no conservation error above 1e-6) and print
# its table. Labelled "bench"; short enough for the normal `ctest -LE scenario`.
if(GLASSGRIND_TESTS AND TARGET bench_app_shapes)
  add_test(NAME bench.app_shapes.quick
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:bench_app_shapes>
      -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_app_shapes.cmake)
  set_tests_properties(bench.app_shapes.quick PROPERTIES LABELS bench TIMEOUT 120)
endif()
