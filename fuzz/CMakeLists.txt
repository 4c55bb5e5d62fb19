# libFuzzer targets of the scenario, sweep and tune loaders (APFPLAN_FUZZ=ON with clang;
# tools/fuzz.sh configures build/fuzz, builds them and runs them).
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]] APFPLAN_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT APFPLAN_HAVE_LIBFUZZER)
  message(FATAL_ERROR "clang++ -fsanitize=fuzzer does not link: libFuzzer's runtime is missing "
                      "(Debian: libclang-rt-14-dev, which tools/setup.sh installs)")
endif()

# The sweep, tune and suite loaders (with the helpers they share, core/experiment/spec_json.cc)
# without what else core/sweep and core/suite hold (runner, database, report, NLopt, the suite's
# generator and evaluation): those need the whole planner, SQLite and OpenCV.
add_library(apfplan_sweep_spec STATIC
  ${PROJECT_SOURCE_DIR}/core/experiment/spec_json.cc
  ${PROJECT_SOURCE_DIR}/core/sweep/spec_json.cc
  ${PROJECT_SOURCE_DIR}/core/sweep/sweep_design.cc
  ${PROJECT_SOURCE_DIR}/core/sweep/sweep_spec.cc
  ${PROJECT_SOURCE_DIR}/core/suite/suite_spec.cc
  ${PROJECT_SOURCE_DIR}/core/sweep/tune_spec.cc)
target_link_libraries(apfplan_sweep_spec PUBLIC apfplan_path PRIVATE apfplan_warnings)

foreach(_target scenario_fuzz sweep_fuzz)
  add_executable(${_target} ${_target}.cc)
  target_link_libraries(${_target} PRIVATE apfplan_warnings)
  target_link_options(${_target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(scenario_fuzz PRIVATE apfplan_scenario)
target_link_libraries(sweep_fuzz PRIVATE apfplan_sweep_spec)
# Sweep entries are resolved against the shipped sweeps' folder, and may load the scenarios.
target_compile_definitions(sweep_fuzz PRIVATE APFPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
