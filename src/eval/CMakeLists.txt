hns_module(eval SOURCES evaluate.cpp bench.cpp collect.cpp teachers.cpp merge.cpp DEPS hns_policy hns_data nlohmann_json::nlohmann_json Threads::Threads)
