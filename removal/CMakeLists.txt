glassgrind_find_cgal()
glassgrind_module(removal PUBLIC glassgrind::geometry PRIVATE CGAL::CGAL)
