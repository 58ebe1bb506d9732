find_package(PkgConfig REQUIRED)
pkg_check_modules(DXFLIB REQUIRED IMPORTED_TARGET dxflib)
glassgrind_module(planner PUBLIC glassgrind::geometry PRIVATE PkgConfig::DXFLIB)
