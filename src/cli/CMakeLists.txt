# box2d_timer.cpp replaces Box2D's step profiler (see there); the executable must export it.
# learning.cpp holds every command and helper that needs LibTorch; without it,
# no_learning.cpp stands in (the one place the build with and without it differ).
if(HNS_WITH_TORCH)
  set(HNS_LEARNING_SOURCE learning.cpp)
else()
  set(HNS_LEARNING_SOURCE no_learning.cpp)
endif()
add_executable(hns main.cpp commands.cpp support.cpp ${HNS_LEARNING_SOURCE} outputs.cpp box2d_timer.cpp openmp_policy.cpp)
target_link_options(hns PRIVATE "LINKER:--export-dynamic-symbol=_ZN7b2TimerC1Ev,--export-dynamic-symbol=_ZN7b2TimerC2Ev,--export-dynamic-symbol=_ZN7b2Timer5ResetEv,--export-dynamic-symbol=_ZNK7b2Timer15GetMillisecondsEv")
target_link_libraries(hns PRIVATE hns_guide hns_serve hns_env hns_replay CLI11::CLI11 fmt::fmt)
if(HNS_WITH_TORCH)
  # The learning module's headers are torch-free; only its library links LibTorch.
  target_link_libraries(hns PRIVATE hns_learn)
endif()
install(TARGETS hns RUNTIME DESTINATION bin)
target_compile_definitions(hns PRIVATE HNS_VERSION="${PROJECT_VERSION}")
