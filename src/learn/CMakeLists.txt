# The only module that includes LibTorch.
hns_module(learn SOURCES samples.cpp model.cpp checkpoint.cpp train.cpp policy.cpp bench.cpp DEPS hns_render ${TORCH_LIBRARIES})
target_compile_options(hns_learn PRIVATE -Wno-unused-parameter)
