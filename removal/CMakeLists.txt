find_package(CGAL 5.5 REQUIRED)
glassgrind_module(removal PUBLIC glassgrind::geometry PRIVATE CGAL::CGAL)
