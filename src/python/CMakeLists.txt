# The Python package `hns` (pybind11): build/python/hns is importable with
# PYTHONPATH=build/python, and `cmake --install` puts it on the interpreter's path.
pybind11_add_module(hns_python MODULE bindings.cpp)
set_target_properties(hns_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${HNS_PYTHON_BUILD_DIR}/hns)
target_link_libraries(hns_python PRIVATE hns_env opencv_core opencv_imgproc opencv_highgui)
target_compile_definitions(hns_python PRIVATE HNS_VERSION="${PROJECT_VERSION}")
if(HNS_WITH_TORCH)
  target_link_libraries(hns_python PRIVATE hns_learn)
  target_compile_definitions(hns_python PRIVATE HNS_WITH_TORCH)
endif()
# The pure-Python part is copied beside the extension on every build.
add_custom_command(TARGET hns_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/hns/__init__.py ${HNS_PYTHON_BUILD_DIR}/hns/__init__.py)
install(TARGETS hns_python LIBRARY DESTINATION ${HNS_PYTHON_INSTALL_DIR}/hns)
install(FILES hns/__init__.py DESTINATION ${HNS_PYTHON_INSTALL_DIR}/hns)
