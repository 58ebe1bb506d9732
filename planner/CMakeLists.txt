find_package(PkgConfig REQUIRED)
pkg_check_modules(DXFLIB REQUIRED IMPORTED_TARGET dxflib)
glassgrind_module(planner PUBLIC glassgrind::geometry glassgrind::process PRIVATE PkgConfig::DXFLIB)
