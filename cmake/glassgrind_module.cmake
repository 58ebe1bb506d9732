# One helper makes every module library: glassgrind_<name>, aliased
# glassgrind::<name>, with its public headers in <name>/include and its
# sources globbed from <name>/src. Every module is installed and exported
# (cmake/glassgrind_install.cmake, docs/packaging.md).
add_library(glassgrind_warnings INTERFACE)
add_library(glassgrind::warnings ALIAS glassgrind_warnings)
target_compile_options(glassgrind_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${GLASSGRIND_WERROR}>:-Werror>)
if(GLASSGRIND_SANITIZE)
  # Directory-wide, not on glassgrind::warnings: this file is included from
  # the top level before any target is made, so every translation unit is
  # instrumented, the Catch2 main (which does not link the warnings) included.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# glassgrind_module(<name> [PUBLIC deps...] [PRIVATE deps...])
function(glassgrind_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
  add_library(glassgrind_${name} STATIC ${sources})
  add_library(glassgrind::${name} ALIAS glassgrind_${name})
  # The public headers as a file set: in the build tree they are used where
  # they are, and install(TARGETS ... FILE_SET HEADERS) copies them to
  # <prefix>/include with the include directory the exported target names.
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp")
  target_sources(glassgrind_${name} PUBLIC FILE_SET HEADERS
    BASE_DIRS "${CMAKE_CURRENT_SOURCE_DIR}/include" FILES ${headers})
  # The warnings are the project's, not a consumer's: build tree only, so
  # the installed targets do not name them.
  target_link_libraries(glassgrind_${name}
    PUBLIC ${ARG_PUBLIC}
    PRIVATE $<BUILD_INTERFACE:glassgrind::warnings> ${ARG_PRIVATE})
  # Installed and exported as glassgrind::<name> (cmake/glassgrind_install.cmake).
  set_target_properties(glassgrind_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON
    EXPORT_NAME ${name})
  set_property(GLOBAL APPEND PROPERTY GLASSGRIND_MODULES glassgrind_${name})
  # No code reads errno after a math function, and without it sqrt is one
  # instruction the compiler can schedule and vectorise (the removal front
  # solver takes several per cycle).
  target_compile_options(glassgrind_${name} PRIVATE -fno-math-errno)
  if(GLASSGRIND_SANITIZE AND "CGAL::CGAL" IN_LIST ARG_PRIVATE)
    # CGAL's arrangement iterators (under every Polygon_set_2 Boolean)
    # static_cast DCEL records to the Arrangement's derived handle types,
    # which UBSan's vptr check reports as a bad downcast (CGAL issues #5241,
    # #9140). Every other UBSan check stays on here.
    target_compile_options(glassgrind_${name} PRIVATE -fno-sanitize=vptr)
  endif()
endfunction()
