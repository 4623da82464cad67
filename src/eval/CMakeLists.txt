hns_module(eval SOURCES runner.cpp evaluate.cpp bench.cpp collect.cpp teachers.cpp merge.cpp
  DEPS hns_policy hns_data hns_render nlohmann_json::nlohmann_json Threads::Threads)
