include(GoogleTest)
add_executable(hns_tests
  config/config_test.cpp
  sim/sim_test.cpp
  policy/policy_test.cpp
  data/dataset_test.cpp
  cli/cli_test.cpp
  render/render_test.cpp
)
target_link_libraries(hns_tests PRIVATE hns_render GTest::gtest GTest::gtest_main ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
target_include_directories(hns_tests PRIVATE ${HDF5_INCLUDE_DIRS})
add_dependencies(hns_tests hns)
target_compile_definitions(hns_tests PRIVATE HNS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HNS_BINARY="$<TARGET_FILE:hns>")
gtest_discover_tests(hns_tests DISCOVERY_TIMEOUT 60)
