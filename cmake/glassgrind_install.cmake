# `cmake --install build --prefix P` and the Debian packages (docs/packaging.md).
# Two install components:
#   Runtime      bin/glassgrind, share/glassgrind/profiles, the man pages, the
#                bash completion, share/doc/glassgrind/copyright
#   Development  the static module libraries, their public headers, the CMake
#                package (glassgrind::<module>) and the pkg-config file
# Included once from the top-level CMakeLists.txt, after every module.
# SPDX-License-Identifier: GPL-3.0-or-later
include(CMakePackageConfigHelpers)

set(GLASSGRIND_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/glassgrind")

# --- Runtime ---------------------------------------------------------------
install(TARGETS glassgrind RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT Runtime)
# where app/src/scenario.cpp looks for them, relative to the executable
install(DIRECTORY "${PROJECT_SOURCE_DIR}/profiles/"
  DESTINATION "${CMAKE_INSTALL_DATADIR}/glassgrind/profiles" COMPONENT Runtime
  FILES_MATCHING PATTERN "*.toml")
install(FILES "${PROJECT_SOURCE_DIR}/LICENSE" RENAME copyright
  DESTINATION "${CMAKE_INSTALL_DOCDIR}" COMPONENT Runtime)
# the man pages and the completion are made from the binary's --help
# (packaging/CMakeLists.txt)

# --- Development -----------------------------------------------------------
get_property(glassgrind_modules GLOBAL PROPERTY GLASSGRIND_MODULES)
install(TARGETS ${glassgrind_modules} EXPORT glassgrindTargets
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT Development
  FILE_SET HEADERS DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}" COMPONENT Development)
install(EXPORT glassgrindTargets NAMESPACE glassgrind::
  DESTINATION "${GLASSGRIND_CMAKE_DIR}" COMPONENT Development)

configure_package_config_file("${PROJECT_SOURCE_DIR}/packaging/glassgrindConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/packaging/glassgrindConfig.cmake"
  INSTALL_DESTINATION "${GLASSGRIND_CMAKE_DIR}")
# 0.x: a new minor version may break the interface
write_basic_package_version_file("${PROJECT_BINARY_DIR}/packaging/glassgrindConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/packaging/glassgrindConfig.cmake"
  "${PROJECT_BINARY_DIR}/packaging/glassgrindConfigVersion.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/glassgrindPrivateDeps.cmake"
  DESTINATION "${GLASSGRIND_CMAKE_DIR}" COMPONENT Development)

# pkg-config: the static libraries in link order, then what they link
# privately (the OpenCV libraries from where the build found them).
set(GLASSGRIND_PC_LIBS "")
foreach(m app render sim removal planner process geometry)
  string(APPEND GLASSGRIND_PC_LIBS " -lglassgrind_${m}")
endforeach()
set(opencv_dirs "")
set(opencv_libs "")
foreach(m imgcodecs imgproc core)
  get_filename_component(dir "${GLASSGRIND_OPENCV_${m}_LIBRARY}" DIRECTORY)
  list(APPEND opencv_dirs "-L${dir}")
  list(APPEND opencv_libs "-lopencv_${m}")
endforeach()
list(REMOVE_DUPLICATES opencv_dirs)
list(JOIN opencv_dirs " " opencv_dirs)
list(JOIN opencv_libs " " opencv_libs)
set(GLASSGRIND_PC_OPENCV_LIBS " ${opencv_dirs} ${opencv_libs}")
configure_file("${PROJECT_SOURCE_DIR}/packaging/glassgrind.pc.in"
  "${PROJECT_BINARY_DIR}/packaging/glassgrind.pc" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/packaging/glassgrind.pc"
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig" COMPONENT Development)

# --- Debian packages (cpack -G DEB in the build folder) ----------------------
# glassgrind_<version>_amd64.deb (Runtime) and glassgrind-dev_<version>_amd64.deb
# (Development). The version is the project's (CMakeLists.txt), as for
# --version, the .pc and glassgrindConfigVersion.cmake.
set(GLASSGRIND_PACKAGE_MAINTAINER "glassgrind maintainers <glassgrind@example.invalid>"
  CACHE STRING "Maintainer field of the Debian packages")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME glassgrind)
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_CONTACT "${GLASSGRIND_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "arc-spline corner planning and material-removal simulation for flat-glass edge grinding")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY "${PROJECT_BINARY_DIR}/package")
set(CPACK_COMPONENTS_ALL Runtime Development)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME glassgrind)
set(CPACK_DEBIAN_RUNTIME_FILE_NAME DEB-DEFAULT)
# Runtime: Depends from dpkg-shlibdeps, i.e. the Debian packages that hold
# the shared libraries the binary really loads (its ELF NEEDED entries).
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
# (CPack puts CPACK_PACKAGE_DESCRIPTION_SUMMARY first and indents these lines)
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION
  "The glassgrind command plans wheel-centre paths for flat-glass edge grinding
(the four-arc corner transition of Ren et al. 2017) and checks them with a
time-stepped simulation that removes material exactly.")
# Development: static libraries have no NEEDED entries for dpkg-shlibdeps to
# read, so its Depends are the -dev packages of what they link and of what the
# public headers include: a subset of scripts/setup-debian.sh's list
# (tests/install/check_package.sh checks that each is in it).
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME glassgrind-dev)
set(CPACK_DEBIAN_DEVELOPMENT_FILE_NAME DEB-DEFAULT)
set(GLASSGRIND_DEV_DEPENDS
  libeigen3-dev libfmt-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libdxflib-dev libzstd-dev pkg-config)
list(JOIN GLASSGRIND_DEV_DEPENDS ", " dev_depends)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS "glassgrind (= ${PROJECT_VERSION}), ${dev_depends}")
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEVELOPMENT_DESCRIPTION
  "glassgrind's C++ libraries (planner, simulation, removal, report pages):
static libraries, headers, a CMake package (find_package(glassgrind),
targets glassgrind::planner, glassgrind::sim, ...) and a pkg-config file.")
include(CPack)
