find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per area keeps failures easy to place; all share the test helpers.
set(TRAILSWARM_TESTS
  test_swarm)

foreach(name IN LISTS TRAILSWARM_TESTS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE trailswarm_tools GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TRAILSWARM_DATA_DIR="${TRAILSWARM_DATA_DIR}"
    TRAILSWARM_CLI="$<TARGET_FILE:trailswarm_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()
