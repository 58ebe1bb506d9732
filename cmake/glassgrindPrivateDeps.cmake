# The libraries the modules link PRIVATE (dxflib, CGAL, OpenCV, zstd), found
# the same way by the build and by the installed glassgrindConfig.cmake:
# the modules are static libraries, so a program linking them links these
# too (docs/packaging.md). No header of theirs is in glassgrind's public
# headers, so a consumer needs them only at link time.
# SPDX-License-Identifier: GPL-3.0-or-later
include_guard(GLOBAL)

# dxflib (planner): Debian ships only a pkg-config file. Makes PkgConfig::DXFLIB.
macro(glassgrind_find_dxflib)
  if(NOT TARGET PkgConfig::DXFLIB)
    find_package(PkgConfig REQUIRED)
    pkg_check_modules(DXFLIB REQUIRED IMPORTED_TARGET dxflib)
  endif()
endmacro()

# CGAL (removal): header-only; CGAL::CGAL carries GMP and MPFR.
macro(glassgrind_find_cgal)
  if(NOT TARGET CGAL::CGAL)
    find_package(CGAL 5.5 REQUIRED)
  endif()
endmacro()

# OpenCV (render): only core, imgproc and imgcodecs, found directly so that
# no GUI or video stack is needed (Debian's OpenCVConfig.cmake comes only
# with the full libopencv-dev). Makes the imported targets
# glassgrind_opencv::core, ::imgproc, ::imgcodecs (headers as SYSTEM).
macro(glassgrind_find_opencv)
  if(NOT TARGET glassgrind_opencv::core)
    find_path(GLASSGRIND_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
    foreach(m core imgproc imgcodecs)
      find_library(GLASSGRIND_OPENCV_${m}_LIBRARY opencv_${m} REQUIRED)
      add_library(glassgrind_opencv::${m} UNKNOWN IMPORTED)
      set_target_properties(glassgrind_opencv::${m} PROPERTIES
        IMPORTED_LOCATION "${GLASSGRIND_OPENCV_${m}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${GLASSGRIND_OPENCV_INCLUDE_DIR}")
    endforeach()
  endif()
endmacro()

# zstd (app, the report's tables): its CMake package where it ships one
# (Debian 12's libzstd-dev does), else pkg-config. Sets GLASSGRIND_ZSTD to
# the target. glassgrind_find_zstd(GLOBAL) makes the targets global (the
# report fuzz target in tests/fuzz compiles the reader in too).
macro(glassgrind_find_zstd)
  find_package(zstd 1.4 CONFIG QUIET ${ARGN})
  if(TARGET zstd::libzstd_shared)
    set(GLASSGRIND_ZSTD zstd::libzstd_shared)
  elseif(TARGET zstd::libzstd_static)
    set(GLASSGRIND_ZSTD zstd::libzstd_static)
  else()
    find_package(PkgConfig REQUIRED)
    if(NOT TARGET PkgConfig::GLASSGRIND_PC_ZSTD)
      pkg_check_modules(GLASSGRIND_PC_ZSTD REQUIRED IMPORTED_TARGET ${ARGN} libzstd>=1.4)
    endif()
    set(GLASSGRIND_ZSTD PkgConfig::GLASSGRIND_PC_ZSTD)
  endif()
endmacro()
