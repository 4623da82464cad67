# One library per module; dependencies point one way:
# config <- sim <- policy <- data <- eval <- render <- learn <- guide <- cli
function(hns_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(hns_${name} STATIC ${M_SOURCES})
  target_include_directories(hns_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(hns_${name} PUBLIC ${M_DEPS})
endfunction()

add_subdirectory(config)
add_subdirectory(sim)
add_subdirectory(policy)
add_subdirectory(data)
add_subdirectory(eval)
add_subdirectory(render)
if(HNS_WITH_TORCH)
  add_subdirectory(learn)
endif()
add_subdirectory(cli)
