find_package(benchmark REQUIRED)
add_executable(trailswarm_bench bench_stages.cpp)
target_link_libraries(trailswarm_bench PRIVATE trailswarm_tools benchmark::benchmark)
# Each kernel on a grid of sizes, and the copy and FMA yardsticks of the floors (peak_fma.cpp is
# compiled per SIMD target by Highway).
add_executable(trailswarm_bench_kernels bench_kernels.cpp peak_fma.cpp)
target_link_libraries(trailswarm_bench_kernels PRIVATE trailswarm_tools benchmark::benchmark
  hwy::hwy)
