hns_module(util SOURCES files.cpp)
