# OpenCV is private to render: only core, imgproc and imgcodecs
# (cmake/glassgrindPrivateDeps.cmake).
glassgrind_find_opencv()
# Boost's header-only base64 iterators encode the pages report.html embeds
# (headers only: nothing for an installed consumer to find).
find_package(Boost 1.74 REQUIRED)
glassgrind_module(render PUBLIC glassgrind::sim
  PRIVATE glassgrind_opencv::core glassgrind_opencv::imgproc glassgrind_opencv::imgcodecs)
target_include_directories(glassgrind_render SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
