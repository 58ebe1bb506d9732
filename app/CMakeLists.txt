# zstd compresses the report's tables (app/src/samples_io.cpp); GLOBAL: the
# report fuzz target (tests/fuzz) compiles the reader in too.
glassgrind_find_zstd(GLOBAL)
set(GLASSGRIND_ZSTD ${GLASSGRIND_ZSTD} CACHE INTERNAL "the zstd library target")

glassgrind_module(app PUBLIC glassgrind::sim glassgrind::render
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE ${GLASSGRIND_ZSTD})
# Profiles named by `profile = "..."` or --machine/--wheel are looked up in
# $GLASSGRIND_PROFILE_PATH, then in the installed profiles folder, found
# relative to the running executable (so an installed or unpacked tree is
# relocatable), then in the source tree's profiles/ (a binary in the build tree).
file(RELATIVE_PATH GLASSGRIND_PROFILE_DIR_FROM_EXE "/${CMAKE_INSTALL_BINDIR}"
  "/${CMAKE_INSTALL_DATADIR}/glassgrind/profiles")
target_compile_definitions(glassgrind_app PRIVATE
  GLASSGRIND_PROFILE_DIR="${PROJECT_SOURCE_DIR}/profiles"
  GLASSGRIND_PROFILE_DIR_FROM_EXE="${GLASSGRIND_PROFILE_DIR_FROM_EXE}")

# --version: the project version and the commit of the tree, read when CMake
# configures; a commit (HEAD or the branch it names moves) configures again.
set(GLASSGRIND_GIT_COMMIT unknown)
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --abbrev=12
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE commit
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_rc)
  if(git_rc EQUAL 0 AND commit)
    set(GLASSGRIND_GIT_COMMIT "${commit}")
  endif()
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --symbolic-full-name HEAD
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE head_ref
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  foreach(f HEAD packed-refs ${head_ref})
    if(EXISTS "${PROJECT_SOURCE_DIR}/.git/${f}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/.git/${f}")
    endif()
  endforeach()
endif()
configure_file(cmake/version.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/version.cpp" @ONLY)
target_sources(glassgrind_app PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/version.cpp")


add_executable(glassgrind main.cpp)
target_link_libraries(glassgrind PRIVATE glassgrind::app glassgrind::warnings)
