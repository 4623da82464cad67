hns_module(sim SOURCES geometry.cpp map.cpp world.cpp noise.cpp step_state.cpp DEPS hns_config box2d::box2d Eigen3::Eigen)
