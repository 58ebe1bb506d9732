# A program that uses glassgrind as an installed C++ package, the way a
# user's project would (tests/install/run_consumer.sh builds and runs it).
# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)
project(glassgrind_consumer LANGUAGES CXX)

set(EXPECTED_VERSION "" CACHE STRING "the version the installed package must have")
find_package(glassgrind ${EXPECTED_VERSION} EXACT CONFIG REQUIRED)
if(NOT glassgrind_VERSION STREQUAL EXPECTED_VERSION)
  message(FATAL_ERROR "installed glassgrind is ${glassgrind_VERSION}, expected ${EXPECTED_VERSION}")
endif()
foreach(t geometry planner removal sim render app)
  if(NOT TARGET glassgrind::${t})
    message(FATAL_ERROR "the package has no target glassgrind::${t}")
  endif()
endforeach()

add_executable(consumer main.cpp)
target_compile_features(consumer PRIVATE cxx_std_20)
target_link_libraries(consumer PRIVATE glassgrind::planner glassgrind::sim glassgrind::removal glassgrind::app)
target_compile_definitions(consumer PRIVATE EXPECTED_VERSION="${EXPECTED_VERSION}")

# Each installed public header compiles alone, with only the include
# directories of the public targets (no CGAL, no OpenCV: their headers must
# not be needed; tests/install/run_consumer.sh also greps for them).
option(CHECK_HEADERS "compile every installed header alone" ON)
if(CHECK_HEADERS)
  set(units "")
  foreach(t geometry planner removal sim render app)
    # the headers the package exports for this target (its HEADERS file set)
    get_target_property(base glassgrind::${t} HEADER_DIRS)
    get_target_property(headers glassgrind::${t} HEADER_SET)
    if(NOT headers)
      message(FATAL_ERROR "glassgrind::${t} exports no headers")
    endif()
    foreach(h ${headers})
      file(RELATIVE_PATH name "${base}" "${h}")
      string(MAKE_C_IDENTIFIER "${name}" id)
      file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/headers/${id}.cpp" "#include <${name}>\n")
      list(APPEND units "${CMAKE_CURRENT_BINARY_DIR}/headers/${id}.cpp")
    endforeach()
  endforeach()
  add_library(headers_alone OBJECT ${units})
  target_compile_features(headers_alone PRIVATE cxx_std_20)
  target_link_libraries(headers_alone PRIVATE glassgrind::app)
endif()
