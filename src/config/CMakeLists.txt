hns_module(config SOURCES setting.cpp config.cpp yaml_io.cpp compare.cpp DEPS yaml-cpp hns_util)
