# Programs embedding trailswarm, built against the installed package:
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build-example
cmake_minimum_required(VERSION 3.25)
project(trailswarm_examples LANGUAGES CXX)
find_package(trailswarm 0.1 REQUIRED)  # C++20, the headers, the library and what it links
# What the examples use of OpenCV themselves: drawing (imgproc), videos and cameras (videoio).
# Their headers are beside OpenCV's core ones, on the include path through trailswarm.
find_library(OPENCV_IMGPROC opencv_imgproc REQUIRED)
find_library(OPENCV_VIDEOIO opencv_videoio REQUIRED)
add_executable(trail_overlay trail_overlay.cpp)
target_link_libraries(trail_overlay PRIVATE trailswarm::trailswarm ${OPENCV_IMGPROC}
  ${OPENCV_VIDEOIO})
add_executable(trail_stream trail_stream.cpp)
target_link_libraries(trail_stream PRIVATE trailswarm::trailswarm ${OPENCV_VIDEOIO})
