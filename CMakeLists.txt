cmake_minimum_required(VERSION 3.25)
project(apfplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(APFPLAN_WERROR "Treat warnings as errors" OFF)
option(APFPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(APFPLAN_BUILD_BENCH "Build the Google Benchmark harness" ON)
option(APFPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(APFPLAN_FUZZ "Build only the libFuzzer targets of fuzz/ (clang; tools/fuzz.sh)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

# ---- repeatable numbers, in every preset and the fuzz build ----
# No floating-point contraction: a fused multiply-add rounds once where a*b + c rounds twice,
# and GCC fuses by default wherever the target has FMA (aarch64, x86-64 with -march=haswell
# and later), clang within an expression, so the closed-loop trajectories would differ by
# target. No fast-math: it lets the compiler reorder sums and assume no NaN or infinity.
# What this does and does not make identical across machines: docs/reliability.md.
foreach(_flags CMAKE_CXX_FLAGS CMAKE_CXX_FLAGS_RELEASE CMAKE_CXX_FLAGS_DEBUG
               CMAKE_CXX_FLAGS_RELWITHDEBINFO CMAKE_CXX_FLAGS_MINSIZEREL)
  if(${_flags} MATCHES "(^| )(-ffast-math|-Ofast|-ffp-contract=(fast|on))")
    message(FATAL_ERROR "${_flags} = '${${_flags}}': apfplan builds without fast-math and with "
                        "-ffp-contract=off so that its numbers repeat across compilers and CPUs")
  endif()
endforeach()
add_compile_options(-ffp-contract=off -fno-fast-math)

# ---- dependencies, all from Debian 12 packages (tools/setup.sh installs them) ----
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(ompl REQUIRED)
find_package(pugixml 1.11 REQUIRED)
find_package(PkgConfig REQUIRED)
# Ipopt 3.11 ships only a pkg-config file; its headers live under coin/ and want -DHAVE_CSTDDEF.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# Debian's libopencv-{core,imgproc,imgcodecs}-dev ship neither a CMake config nor a .pc file
# (both come with the 1 GB libopencv-dev), so cmake/FindOpenCVParts.cmake finds the three.
find_package(OpenCVParts REQUIRED)

add_library(apfplan_ompl INTERFACE)
target_include_directories(apfplan_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(apfplan_ompl INTERFACE ${OMPL_LIBRARIES})

# ---- warnings and sanitizers for our own targets ----
add_library(apfplan_warnings INTERFACE)
target_compile_options(apfplan_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused
                       -Woverloaded-virtual -Wdouble-promotion -Wformat=2
                       -Wimplicit-fallthrough)
if(APFPLAN_WERROR)
  target_compile_options(apfplan_warnings INTERFACE -Werror)
endif()
if(APFPLAN_SANITIZE)
  target_compile_options(apfplan_warnings INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(apfplan_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(APFPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "APFPLAN_FUZZ needs clang (libFuzzer): configure with CXX=clang++ "
                        "in its own build folder, as tools/fuzz.sh does")
  endif()
  # Coverage for libFuzzer in every library the targets link; the targets add the fuzzer's main.
  target_compile_options(apfplan_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(apfplan_warnings INTERFACE -fsanitize=address,undefined)
endif()

# ---- version and git revision, baked into the binary and refreshed on every build ----
set(APFPLAN_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cc)
add_custom_target(apfplan_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUTPUT=${APFPLAN_BUILD_INFO}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${APFPLAN_BUILD_INFO}
  COMMENT "Recording version and git revision")

# ---- the library: one static library per stage directory, apfplan_core links them all ----
# apfplan_module(NAME DEPS ...): core/NAME/*.cc becomes apfplan_NAME.
function(apfplan_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;EXTRA_SOURCES" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/${name}/*.cc)
  if(NOT _sources AND NOT ARG_EXTRA_SOURCES)
    add_library(apfplan_${name} INTERFACE)  # a stage directory that has no code yet
    target_include_directories(apfplan_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(apfplan_${name} INTERFACE ${ARG_DEPS})
    return()
  endif()
  add_library(apfplan_${name} STATIC ${_sources} ${ARG_EXTRA_SOURCES})
  target_include_directories(apfplan_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(apfplan_${name} PUBLIC ${ARG_DEPS} PRIVATE apfplan_warnings)
endfunction()

apfplan_module(common DEPS Eigen3::Eigen nlohmann_json::nlohmann_json OpenSSL::Crypto
               Threads::Threads EXTRA_SOURCES ${APFPLAN_BUILD_INFO})
add_dependencies(apfplan_common apfplan_build_info)
apfplan_module(params DEPS apfplan_common)
apfplan_module(geometry DEPS apfplan_common)
apfplan_module(scenario DEPS apfplan_params apfplan_geometry apfplan_solver)
apfplan_module(solver DEPS apfplan_common PkgConfig::IPOPT)
apfplan_module(field DEPS apfplan_scenario)
apfplan_module(path DEPS apfplan_field apfplan_solver apfplan_ompl)
if(APFPLAN_FUZZ)
  # The loaders' fuzz targets need the modules up to path (the guide-line names) and the loader
  # sources of core/sweep, core/suite and core/experiment (fuzz/CMakeLists.txt); none of the
  # rest, nor the command, tests or benchmarks.
  add_subdirectory(fuzz)
  return()
endif()
apfplan_module(speed DEPS apfplan_path)
apfplan_module(planner DEPS apfplan_speed)
apfplan_module(sim DEPS apfplan_planner)
apfplan_module(eval DEPS apfplan_sim)
apfplan_module(experiment DEPS apfplan_eval apfplan_commonroad)
apfplan_module(render DEPS apfplan_eval OpenCVParts::OpenCVParts)
apfplan_module(stress DEPS apfplan_experiment)
apfplan_module(suite DEPS apfplan_experiment apfplan_render apfplan_stress)
apfplan_module(sweep DEPS apfplan_suite apfplan_experiment apfplan_render NLopt::nlopt
               SQLite::SQLite3)
apfplan_module(reproduce DEPS apfplan_suite apfplan_render)
apfplan_module(commonroad DEPS apfplan_eval pugixml::pugixml)
apfplan_module(benchmark DEPS apfplan_commonroad apfplan_sweep)

# The asan preset builds in unity mode (CMAKE_UNITY_BUILD: one translation unit per target,
# which almost halves the instrumented build's time). These files compile on their own: the
# first three define file-local helpers under the same names as a sibling's (kNan, px, kInf,
# ...), core/suite/passing_scenario.cc under those of core/stress/random_scenario.cc (kPi,
# kBrakeDecel, clothoid), its sibling before it moved to core/suite, and the last one gives a
# named struct members of file-local types, which g++ flags (-Wsubobject-linkage) once the
# file is included into another. A new clash shows as a redefinition error or that warning in
# the asan build. The paper figures keep their helpers in render::paper, the parts of Axes
# theirs in render::axes_internal (paper_style.h, axes_internal.h), and the IPM its in
# ipm_detail, and so build in the unity file.
set_source_files_properties(
  core/render/figure.cc core/render/run_data.cc
  core/speed/st_graph.cc core/suite/passing_scenario.cc core/sweep/sweep_db.cc
  DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

add_library(apfplan_core INTERFACE)
target_link_libraries(apfplan_core INTERFACE apfplan_common apfplan_params apfplan_geometry
                      apfplan_scenario apfplan_solver apfplan_field apfplan_path apfplan_speed
                      apfplan_planner apfplan_sim apfplan_eval apfplan_experiment apfplan_render
                      apfplan_sweep
                      apfplan_stress apfplan_suite apfplan_reproduce apfplan_commonroad apfplan_benchmark)

# ---- the command ----
file(GLOB APFPLAN_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cc)
add_executable(apfplan ${APFPLAN_APP_SOURCES})
target_link_libraries(apfplan PRIVATE apfplan_core apfplan_warnings)

if(APFPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(APFPLAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
