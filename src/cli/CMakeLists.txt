add_executable(hns main.cpp commands.cpp)
target_link_libraries(hns PRIVATE hns_render CLI11::CLI11 fmt::fmt)
