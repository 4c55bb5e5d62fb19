find_package(GTest REQUIRED)
include(GoogleTest)

# tests/<module>/*_test.cc becomes apfplan_<module>_tests, linked against apfplan_<module>
# only (so that one stage's tests build while another stage is being worked on); the tests
# under tests/integration/ link the whole library and drive the apfplan binary.
# Reproduce.CommittedTablesEqualAFreshReproduction reads the committed tables from git; in a
# tree without git (a source tarball) it reads this copy, taken at the first configure (so
# before tools/reproduce.sh overwrites results/paper) and never refreshed.
set(APFPLAN_COMMITTED_TABLES ${CMAKE_BINARY_DIR}/committed_tables)
if(NOT EXISTS ${APFPLAN_COMMITTED_TABLES} AND EXISTS ${PROJECT_SOURCE_DIR}/results/paper/tables)
  file(COPY ${PROJECT_SOURCE_DIR}/results/paper/tables/ DESTINATION ${APFPLAN_COMMITTED_TABLES})
endif()

file(GLOB _test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir ${_test_dirs})
  if(NOT IS_DIRECTORY ${_dir})
    continue()
  endif()
  get_filename_component(_module ${_dir} NAME)
  file(GLOB _sources CONFIGURE_DEPENDS ${_dir}/*_test.cc)
  if(NOT _sources)
    continue()
  endif()
  set(_target apfplan_${_module}_tests)
  add_executable(${_target} ${_sources})
  if(TARGET apfplan_${_module})
    target_link_libraries(${_target} PRIVATE apfplan_${_module})
  else()
    target_link_libraries(${_target} PRIVATE apfplan_core)
  endif()
  target_link_libraries(${_target} PRIVATE GTest::gtest_main GTest::gmock apfplan_warnings)
  target_compile_definitions(${_target} PRIVATE
    APFPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    APFPLAN_BINARY="$<TARGET_FILE:apfplan>"
    APFPLAN_COMMITTED_TABLES="${APFPLAN_COMMITTED_TABLES}"
    APFPLAN_INSTRUMENTED=$<BOOL:${APFPLAN_SANITIZE}>)  # tests/common/workload.h
  if(_module STREQUAL "integration" OR _module STREQUAL "cli" OR _module STREQUAL "sweep"
     OR _module STREQUAL "stress" OR _module STREQUAL "suite")
    add_dependencies(${_target} apfplan)  # these drive the binary
  endif()
  gtest_discover_tests(${_target} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()
# The solver cross-check runs at the registry's defaults (solver.tolerance, max_iterations).
target_link_libraries(apfplan_solver_tests PRIVATE apfplan_params)
# The paper figures' tests draw from runs made by the experiment layer's batch.
target_link_libraries(apfplan_render_tests PRIVATE apfplan_experiment)

# Every table between copy markers in README.md and docs/ is its committed source's copy
# (tools/readme_results.py names the sources); it fails when either side is edited alone.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Docs.TablesAreCopiesOfTheirCommittedSources
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/readme_results.py --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The structure limits (issue 28: file and function lengths, planner.cc, no stage below the
# planner including it); skipped when Universal Ctags is absent.
add_test(NAME Structure.FileAndFunctionLengthsAndLayersHold
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/structure_check.py ${PROJECT_SOURCE_DIR}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Structure.FileAndFunctionLengthsAndLayersHold PROPERTIES SKIP_RETURN_CODE 77)
# CommonRoad solutions judged apart from the tool (tools/solution_check.py, with Shapely): Debian's
# own python3, where python3-shapely installs, before any other on the PATH.
find_program(APFPLAN_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT APFPLAN_DEBIAN_PYTHON3)
  set(APFPLAN_DEBIAN_PYTHON3 ${Python3_EXECUTABLE})
endif()
add_test(NAME SolutionCheck.TheSolutionsJudgedApartFromTheToolAgreeAndACheckThatCanFail
         COMMAND ${PROJECT_SOURCE_DIR}/tests/tools/solution_check_test.sh $<TARGET_FILE:apfplan>
                 ${APFPLAN_DEBIAN_PYTHON3})
set_tests_properties(SolutionCheck.TheSolutionsJudgedApartFromTheToolAgreeAndACheckThatCanFail
                     PROPERTIES SKIP_RETURN_CODE 77)
