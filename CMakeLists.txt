cmake_minimum_required(VERSION 3.20)
# C is enabled because FindHDF5's try_compile needs it.
project(hns VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Bit-identical trajectories need the same float arithmetic everywhere: no FMA contraction.
add_compile_options(-Wall -Wextra -ffp-contract=off)

option(HNS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HNS_WITH_TORCH "Build the learning module (LibTorch)" ON)
# scripts/test --sanitize: AddressSanitizer and UndefinedBehaviorSanitizer on hns's own code.
option(HNS_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(HNS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(box2d REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Threads REQUIRED)
if(HNS_WITH_TORCH)
  # Debian's libtorch-dev by default; a user's own (CUDA) build through -DTorch_DIR=...
  find_package(Torch REQUIRED)
endif()

# The Python package needs pybind11 (Debian: pybind11-dev) and an interpreter
# with numpy; Debian's own python3 (where python3-numpy and python3-pytest live)
# is preferred over another python3 earlier on PATH. -DPython3_EXECUTABLE=... picks one.
option(HNS_WITH_PYTHON "Build the Python package hns (pybind11)" ON)
if(HNS_WITH_PYTHON)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set(HNS_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python)
    set(HNS_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
        CACHE STRING "where cmake --install puts the Python package, under the prefix")
    message(STATUS "hns: Python package for ${Python3_EXECUTABLE} in ${HNS_PYTHON_BUILD_DIR}")
  else()
    message(STATUS "hns: no pybind11 or Python 3 development files: the Python package is not built")
    set(HNS_WITH_PYTHON OFF)
  endif()
endif()

add_subdirectory(src)

if(HNS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
