hns_module(config SOURCES config.cpp yaml_io.cpp compare.cpp DEPS yaml-cpp)
