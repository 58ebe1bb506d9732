# zstd compresses the report's tables (app/src/samples_io.cpp): its CMake
# package where it ships one (Debian 12's libzstd-dev does), else pkg-config.
# GLOBAL: the report fuzz target (tests/fuzz) compiles the reader in too.
find_package(zstd 1.4 CONFIG QUIET GLOBAL)
if(TARGET zstd::libzstd_shared)
  set(GLASSGRIND_ZSTD zstd::libzstd_shared)
elseif(TARGET zstd::libzstd_static)
  set(GLASSGRIND_ZSTD zstd::libzstd_static)
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GLASSGRIND_PC_ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd>=1.4)
  set(GLASSGRIND_ZSTD PkgConfig::GLASSGRIND_PC_ZSTD)
endif()
set(GLASSGRIND_ZSTD ${GLASSGRIND_ZSTD} CACHE INTERNAL "the zstd library target")

glassgrind_module(app PUBLIC glassgrind::sim glassgrind::render
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE ${GLASSGRIND_ZSTD})
add_executable(glassgrind main.cpp)
target_link_libraries(glassgrind PRIVATE glassgrind::app glassgrind::warnings)
