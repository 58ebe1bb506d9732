# OpenCV is private to render: only core, imgproc and imgcodecs, found
# directly so that no GUI or video stack is needed.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(m core imgproc imgcodecs)
  find_library(OPENCV_${m}_LIBRARY opencv_${m} REQUIRED)
  list(APPEND OPENCV_LIBS ${OPENCV_${m}_LIBRARY})
endforeach()
# Boost's header-only base64 iterators encode the pages report.html embeds.
find_package(Boost 1.74 REQUIRED)
glassgrind_module(render PUBLIC glassgrind::sim PRIVATE ${OPENCV_LIBS} Boost::headers)
target_include_directories(glassgrind_render SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
