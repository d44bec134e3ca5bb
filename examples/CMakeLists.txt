# A program embedding trailswarm, built against the installed package:
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build-example
cmake_minimum_required(VERSION 3.25)
project(trail_overlay LANGUAGES CXX)
find_package(trailswarm 0.1 REQUIRED)  # also defines OpenCV::<module>, videoio included
add_executable(trail_overlay trail_overlay.cpp)
target_link_libraries(trail_overlay PRIVATE trailswarm::trailswarm OpenCV::videoio)
