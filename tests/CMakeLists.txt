include(GoogleTest)
add_executable(hns_tests
  config/config_test.cpp
  sim/sim_test.cpp
  policy/policy_test.cpp
  data/dataset_test.cpp
)
target_link_libraries(hns_tests PRIVATE hns_eval GTest::gtest GTest::gtest_main)
target_compile_definitions(hns_tests PRIVATE HNS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HNS_BINARY="$<TARGET_FILE:hns>")
gtest_discover_tests(hns_tests DISCOVERY_TIMEOUT 60)
