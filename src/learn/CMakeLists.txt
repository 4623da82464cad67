# The only module that includes LibTorch.
hns_module(learn SOURCES samples.cpp model.cpp checkpoint.cpp loss.cpp train.cpp policy.cpp bench.cpp gradcam.cpp analyze.cpp
  DEPS hns_render ${TORCH_LIBRARIES} opencv_imgproc opencv_imgcodecs)
target_compile_options(hns_learn PRIVATE -Wno-unused-parameter)
