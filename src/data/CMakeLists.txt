hns_module(data SOURCES dataset.cpp DEPS hns_sim ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
target_include_directories(hns_data PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_options(hns_data PRIVATE -Wno-deprecated-copy)
