# The only module that includes LibTorch.
hns_module(learn SOURCES samples.cpp augment.cpp stream.cpp methods.cpp forward.cpp stage_reuse.cpp model.cpp checkpoint.cpp loss.cpp train.cpp policy.cpp bench.cpp gradcam.cpp analyze.cpp export.cpp
  distributed.cpp
  DEPS hns_render hns_data hns_policy ${TORCH_LIBRARIES} opencv_imgproc opencv_imgcodecs)
target_compile_options(hns_learn PRIVATE -Wno-unused-parameter)

# Distributed training needs LibTorch's c10d with Gloo (Debian's: libgloo-dev for
# the headers). Without them `hns train --world-size W` with W > 1 says so.
find_file(HNS_C10D_GLOO_HEADER torch/csrc/distributed/c10d/ProcessGroupGloo.hpp PATHS ${TORCH_INCLUDE_DIRS} NO_DEFAULT_PATH)
find_path(HNS_GLOO_INCLUDE_DIR gloo/config.h HINTS ${TORCH_INCLUDE_DIRS})
if(HNS_C10D_GLOO_HEADER AND HNS_GLOO_INCLUDE_DIR)
  target_compile_definitions(hns_learn PRIVATE HNS_WITH_GLOO)
  target_include_directories(hns_learn PRIVATE ${HNS_GLOO_INCLUDE_DIR})
  message(STATUS "hns: distributed training over c10d/Gloo")
else()
  message(STATUS "hns: no c10d/Gloo headers (libgloo-dev): training runs in one process only")
endif()
# export.cpp writes robomimic's layout with HDF5's C API.
target_include_directories(hns_learn PRIVATE ${HDF5_INCLUDE_DIRS})
