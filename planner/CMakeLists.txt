glassgrind_find_dxflib()
glassgrind_module(planner PUBLIC glassgrind::geometry glassgrind::process PRIVATE PkgConfig::DXFLIB)
