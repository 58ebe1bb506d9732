# OpenCV is private to render: only core, imgproc and imgcodecs
# (cmake/glassgrindPrivateDeps.cmake).
glassgrind_find_opencv()
glassgrind_module(render PUBLIC glassgrind::sim
  PRIVATE glassgrind_opencv::core glassgrind_opencv::imgproc glassgrind_opencv::imgcodecs)
