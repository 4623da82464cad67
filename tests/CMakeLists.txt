include(GoogleTest)
add_executable(hns_tests
  config/config_test.cpp
  sim/sim_test.cpp
  sim/noise_test.cpp
  policy/policy_test.cpp
  policy/rollout_test.cpp
  policy/collaboration_test.cpp
  eval/runner_test.cpp
  eval/eval_json_test.cpp
  data/dataset_test.cpp
  cli/cli_test.cpp
  cli/shard_test.cpp
  render/render_test.cpp
  guide/guide_test.cpp
  util/files_test.cpp
  serve/serve_test.cpp
  serve/experimenter_test.cpp
)
target_link_libraries(hns_tests PRIVATE hns_guide hns_serve GTest::gtest GTest::gtest_main ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
target_include_directories(hns_tests PRIVATE ${HDF5_INCLUDE_DIRS})
add_dependencies(hns_tests hns)
target_compile_definitions(hns_tests PRIVATE HNS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HNS_BINARY="$<TARGET_FILE:hns>")
gtest_discover_tests(hns_tests DISCOVERY_TIMEOUT 60)

if(HNS_WITH_TORCH)
  # LibTorch tests in their own binary: the others build without torch headers.
  add_executable(hns_learn_tests learn/learn_test.cpp learn/samples_test.cpp learn/augment_test.cpp
    learn/analyze_team_test.cpp)
  target_link_libraries(hns_learn_tests PRIVATE hns_learn hns_eval hns_guide GTest::gtest GTest::gtest_main)
  gtest_discover_tests(hns_learn_tests DISCOVERY_TIMEOUT 120)
  # Distributed training: real `hns train` ranks on 127.0.0.1 (builds with c10d/Gloo).
  if(HNS_C10D_GLOO_HEADER AND HNS_GLOO_INCLUDE_DIR)
    add_executable(hns_distributed_tests learn/distributed_test.cpp)
    target_link_libraries(hns_distributed_tests PRIVATE hns_learn hns_eval GTest::gtest GTest::gtest_main)
    add_dependencies(hns_distributed_tests hns)
    target_compile_definitions(hns_distributed_tests PRIVATE HNS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HNS_BINARY="$<TARGET_FILE:hns>")
    gtest_discover_tests(hns_distributed_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
    add_test(NAME cluster_train_rank
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/learn/cluster_test.sh $<TARGET_FILE:hns> ${PROJECT_SOURCE_DIR})
    set_tests_properties(cluster_train_rank PROPERTIES TIMEOUT 400)
  endif()
  # The whole path on the smoke profile through studies/smoke.yaml: collect, guide, aggregate,
  # train every method, play every row and the mixed team, make the table.
  add_test(NAME smoke_pipeline
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/smoke_study.sh $<TARGET_FILE:hns> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/smoke)
  set_tests_properties(smoke_pipeline PROPERTIES TIMEOUT 900)
  # The mutation fuzzer (scripts/fuzz SECONDS runs it); its saved crashers and a short
  # run of each target are tests.
  add_executable(hns_fuzz fuzz/fuzz.cpp)
  target_link_libraries(hns_fuzz PRIVATE hns_learn hns_guide)
  target_compile_definitions(hns_fuzz PRIVATE HNS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(target config dataset checkpoint)
    add_test(NAME fuzz_${target}_short COMMAND hns_fuzz ${target} 10 --out ${CMAKE_BINARY_DIR}/fuzz-findings)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${target})
      add_test(NAME fuzz_${target}_regressions
        COMMAND hns_fuzz ${target} --replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${target}
                --out ${CMAKE_BINARY_DIR}/fuzz-findings)
    endif()
  endforeach()
endif()

# The guide window in a real X server (Xvfb), driven by xdotool.
# The floors: which module may include which (and LibTorch only in learn/).
add_test(NAME layering COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering.sh ${PROJECT_SOURCE_DIR})
add_test(NAME guide_window_xvfb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/guide/window_test.sh $<TARGET_FILE:hns>)
set_tests_properties(guide_window_xvfb PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 RUN_SERIAL TRUE)
# The browser page (hns guide --serve) in headless Chromium, two participants at once.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME guide_browser COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/guide/browser_test.py $<TARGET_FILE:hns>)
  set_tests_properties(guide_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
  # The experimenter's page in headless Chromium, eight live sessions listed.
  add_test(NAME guide_experimenter COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/guide/experimenter_test.py $<TARGET_FILE:hns>)
  set_tests_properties(guide_experimenter PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# Every writer on a full disk (a tmpfs in a private mount namespace; skipped where none can be had).
if(HNS_WITH_TORCH)
  add_test(NAME full_disk COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/full_disk_test.sh $<TARGET_FILE:hns> ${PROJECT_SOURCE_DIR})
  set_tests_properties(full_disk PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# Every hns command the README and docs/ show parses as written.
add_test(NAME doc_commands COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/doc_commands_test.sh $<TARGET_FILE:hns> ${PROJECT_SOURCE_DIR})

# Every relative link and #anchor in README.md, docs/ and results/ resolves.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME doc_links COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/doc_links_test.py ${PROJECT_SOURCE_DIR})
  # scripts/study against a stand-in hns (status, run, tables, bad study files), and every
  # committed study table and README's headline equal to what `scripts/study tables` writes.
  add_test(NAME study COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/study_test.py ${PROJECT_SOURCE_DIR})
  file(GLOB HNS_STUDIES ${PROJECT_SOURCE_DIR}/studies/*.yaml)
  add_test(NAME study_tables COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/study tables --check ${HNS_STUDIES})
endif()

# cmake --install into a scratch prefix: the binary and the Python package work from there.
if(HNS_WITH_PYTHON)
  set(HNS_INSTALL_TEST_PYTHON ${Python3_EXECUTABLE})
endif()
add_test(NAME install_tree COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/install_test.sh ${CMAKE_BINARY_DIR} ${HNS_INSTALL_TEST_PYTHON})

# A pytest file of tests/python as one ctest, registered where the interpreter has its modules.
function(hns_pytest name file modules timeout environment)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import ${modules}"
                  RESULT_VARIABLE missing OUTPUT_QUIET ERROR_QUIET)
  if(missing)
    message(STATUS "hns: ${Python3_EXECUTABLE} lacks ${modules}: ${name} is not registered")
    return()
  endif()
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/${file})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout})
  if(environment)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${environment}")
  endif()
endfunction()

# The Python package (pytest from Debian's python3-pytest), against the CLI.
if(HNS_WITH_PYTHON)
  hns_pytest(python_api test_python_api.py "pytest, numpy, h5py" 600
    "PYTHONPATH=${HNS_PYTHON_BUILD_DIR};HNS_BIN=$<TARGET_FILE:hns>")
endif()

# scripts/study_figures.py on a hand-made study (pytest, Debian's python3-matplotlib): no package needed.
if(Python3_Interpreter_FOUND)
  hns_pytest(study_figures test_study_figures.py "pytest, matplotlib, yaml" 300 "")
endif()
