hns_module(config SOURCES config.cpp yaml_io.cpp DEPS yaml-cpp)
