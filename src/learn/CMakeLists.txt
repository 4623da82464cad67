# The only module that includes LibTorch.
hns_module(learn SOURCES samples.cpp augment.cpp stream.cpp methods.cpp forward.cpp stage_reuse.cpp model.cpp checkpoint.cpp loss.cpp net_modes.cpp train.cpp train_request.cpp precision.cpp policy.cpp int8.cpp int8_calibration.cpp bench.cpp gradcam.cpp analyze.cpp analyze_team.cpp export.cpp
  distributed.cpp
  DEPS hns_render hns_data hns_policy ${TORCH_LIBRARIES} opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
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

# eval.precision = int8 runs the encoders on oneDNN's int8 convolutions directly
# (Debian's libdnnl-dev: the same oneDNN Debian's LibTorch links). Without it, or
# with -DHNS_WITH_ONEDNN=OFF (a LibTorch that bundles another oneDNN), int8 says so.
option(HNS_WITH_ONEDNN "int8 inference through oneDNN (libdnnl-dev)" ON)
# Debian's oneDNN is built with an OpenCL GPU runtime: its CMake config fails hard
# without OpenCL's development files (ocl-icd-opencl-dev), so look for them first.
if(HNS_WITH_ONEDNN)
  find_package(OpenCL QUIET)
  find_path(HNS_DNNL_CONFIG_DIR dnnl-config.cmake PATH_SUFFIXES lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/dnnl)
  if(OpenCL_FOUND OR NOT EXISTS "${HNS_DNNL_CONFIG_DIR}/FindOpenCL.cmake")
    find_package(dnnl CONFIG QUIET)
  else()
    message(STATUS "hns: oneDNN needs OpenCL's development files (ocl-icd-opencl-dev)")
  endif()
endif()
if(HNS_WITH_ONEDNN AND dnnl_FOUND)
  target_compile_definitions(hns_learn PRIVATE HNS_WITH_ONEDNN)
  target_link_libraries(hns_learn PRIVATE DNNL::dnnl)
  message(STATUS "hns: int8 inference through oneDNN ${dnnl_VERSION}")
else()
  message(STATUS "hns: no oneDNN (libdnnl-dev): eval.precision=int8 is refused")
endif()
