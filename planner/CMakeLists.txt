glassgrind_find_dxflib()
glassgrind_module(planner PUBLIC glassgrind::geometry PRIVATE PkgConfig::DXFLIB)
