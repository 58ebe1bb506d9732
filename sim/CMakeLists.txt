glassgrind_module(sim PUBLIC glassgrind::planner glassgrind::removal)
