find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per area keeps failures easy to place; all share the test helpers.
set(TRAILSWARM_TESTS
  test_swarm
  test_ego_mask
  test_receptive_field
  test_config
  test_rng
  test_conspicuity
  test_field
  test_motion
  test_appearance
  test_blob
  test_detector
  test_trail_model
  test_simd
  test_resample
  test_stream
  test_bench
  test_allocations
  test_cli
  test_real_data
  test_eval
  test_robustness_inputs
  test_robustness_scenes
  test_robustness_soak)

foreach(name IN LISTS TRAILSWARM_TESTS)
  add_executable(${name} ${name}.cpp opencv_serial_under_tsan.cpp)
  target_link_libraries(${name} PRIVATE trailswarm_tools GTest::gtest_main)
  # Options and frames are built from partial and designated aggregate initialisers here, which
  # GCC 12 warns about (the members left out take their defaults, as intended).
  target_compile_options(${name} PRIVATE -Wno-missing-field-initializers)
  target_compile_definitions(${name} PRIVATE
    TRAILSWARM_DATA_DIR="${TRAILSWARM_DATA_DIR}"
    TRAILSWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TRAILSWARM_RELEASE="${PROJECT_VERSION}"
    TRAILSWARM_CLI="$<TARGET_FILE:trailswarm_cli>")
  add_dependencies(${name} trailswarm_cli)  # the CLI tests run the built tool
  # Labelled by executable, so a run can pick executables (ctest -L; scripts/test-arm64.sh does).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS ${name})
endforeach()
