find_package(Catch2 2.13 REQUIRED)
include(Catch)
add_library(glassgrind_catch_main STATIC catch_main.cpp)
target_link_libraries(glassgrind_catch_main PUBLIC Catch2::Catch2)

# One test program per module: tests/<module>/test_*.cpp.
function(glassgrind_tests module)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/test_*.cpp")
  if(NOT sources)
    return()
  endif()
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE glassgrind_catch_main
    glassgrind::${module} glassgrind::warnings ${ARGN})
  target_compile_definitions(test_${module} PRIVATE
    GLASSGRIND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(test_${module} WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    PROPERTIES LABELS ${module})
endfunction()

glassgrind_tests(geometry)
glassgrind_tests(process)
glassgrind_tests(planner)
glassgrind_tests(sim)
glassgrind_tests(removal)
glassgrind_tests(render)
glassgrind_tests(app)
add_subdirectory(install)

# Each scenario is its own CTest test (label "scenario"); scripts/test.sh
# runs them all at once through `glassgrind check scenarios/` instead.
file(GLOB scenario_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/scenarios/*/scenario.toml")
foreach(f ${scenario_files})
  get_filename_component(dir ${f} DIRECTORY)
  get_filename_component(name ${dir} NAME)
  add_test(NAME scenario.${name} COMMAND glassgrind check ${f})
  set_tests_properties(scenario.${name} PROPERTIES LABELS scenario)
endforeach()

# report.html in headless Chromium (label "browser").
add_subdirectory(browser)

# The app tests also run the glassgrind binary itself.
if(TARGET test_app)
  target_compile_definitions(test_app PRIVATE GLASSGRIND_BINARY="$<TARGET_FILE:glassgrind>")
  add_dependencies(test_app glassgrind)
endif()
