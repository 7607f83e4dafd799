cmake_minimum_required(VERSION 3.16)
project(fabl_core VERSION 0.1.0 LANGUAGES CXX)

option(FABL_NATIVE "Compile for this machine's CPU (-march=native); the 1 us classification target relies on AVX2/FMA" ON)
option(FABL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BUILD_TESTING "Build the unit tests" ON)
option(FABL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(fabl_core
  src/baxter_reader.cpp
  src/cad60_reader.cpp
  src/dataset.cpp
  src/evaluation.cpp
  src/fabl_model.cpp
  src/fabl_solver.cpp
  src/generic_reader.cpp
  src/group_structure.cpp
  src/histogram_features.cpp
  src/incremental_histograms.cpp
  src/incremental_pyramid.cpp
  src/joint_layout.cpp
  src/model_io.cpp
  src/msr_reader.cpp
  src/pyramid_features.cpp
  src/pyramid_step.cpp
  src/report_svg.cpp
  src/skeleton_sequence.cpp
  src/streaming_recognizer.cpp
  src/synthetic_gestures.cpp
  src/training.cpp
)
add_library(fabl_core::fabl_core ALIAS fabl_core)
# The streaming recogniser's score updates take 1/sqrt of ~150 values per frame, its pyramid windows
# ~1400 square roots per decision; one at a time their latency was the bottleneck. Without errno and FP-exception semantics (neither is used there) the compiler
# vectorises that loop; both flags leave every rounded result unchanged.
set_source_files_properties(src/incremental_histograms.cpp src/incremental_pyramid.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
target_compile_features(fabl_core PUBLIC cxx_std_17)
target_include_directories(fabl_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(fabl_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
target_compile_options(fabl_core PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(fabl_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(FABL_NATIVE)
  # PUBLIC: Eigen's fixed-size types must be compiled with the same vector width on both sides of the
  # library boundary, so every consumer gets the same flags. AVX-512 stays off: GCC 12 floods Eigen code
  # with false -Wmaybe-uninitialized warnings there, and AVX2/FMA already meet the speed targets.
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=native -mno-avx512f" FABL_HAS_MNO_AVX512)
  if(FABL_HAS_MNO_AVX512)
    target_compile_options(fabl_core PUBLIC -march=native -mno-avx512f)
  else()
    target_compile_options(fabl_core PUBLIC -march=native)
  endif()
endif()
if(FABL_SANITIZE)
  target_compile_options(fabl_core PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(fabl_core PUBLIC -fsanitize=address,undefined)
endif()

# Where the installed tool finds the shipped layouts (config/layouts at the workspace root).
set(FABL_CONFIG_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../config)
set(FABL_SHARE_DIR share/fabl_core)

add_executable(fabl
  app/fabl_main.cpp
  app/cli_common.cpp
  app/cli_eval.cpp
  app/cli_predict.cpp
  app/cli_synth.cpp
  app/cli_train.cpp
  app/json_report.cpp
  app/report.cpp
)
target_link_libraries(fabl PRIVATE fabl_core CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_options(fabl PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(fabl PRIVATE
  FABL_CONFIG_SOURCE_DIR="${FABL_CONFIG_SOURCE_DIR}"
  FABL_SHARE_DIR="${FABL_SHARE_DIR}"
  FABL_VERSION="${PROJECT_VERSION}")

include(GNUInstallDirs)
install(TARGETS fabl_core EXPORT fabl_coreTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS fabl EXPORT fabl_coreTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${FABL_CONFIG_SOURCE_DIR}/layouts DESTINATION ${FABL_SHARE_DIR})
install(EXPORT fabl_coreTargets NAMESPACE fabl_core:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fabl_core)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/fabl_coreConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/fabl_coreConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fabl_core)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fabl_coreConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/fabl_coreConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/fabl_coreConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fabl_core)

# Real data sets live outside the repository; tests and benchmarks that need them skip without them.
set(FABL_DATASETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../shared/datasets CACHE PATH "Folder with the real data sets")

if(BUILD_TESTING)
  include(CTest)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(FABL_TESTS
    test_baxter_reader
    test_evaluation
    test_histogram_features
    test_joint_layout
    test_model_io
    test_solver
    test_streaming_recognizer
    test_pyramid_features
    test_msr_reader
    test_dataset_readers
    test_body_part_selection
    test_pyramid_step
  )
  foreach(t ${FABL_TESTS})
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE fabl_core GTest::gtest GTest::gtest_main)
    target_compile_options(${t} PRIVATE -Wall -Wextra)
    target_compile_definitions(${t} PRIVATE FABL_CONFIG_SOURCE_DIR="${FABL_CONFIG_SOURCE_DIR}")
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
  endforeach()
  # A test of internals (quantize_weights()).
  target_include_directories(test_pyramid_step PRIVATE src)
endif()

if(FABL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_fabl bench/bench_fabl.cpp)
  target_link_libraries(bench_fabl PRIVATE fabl_core benchmark::benchmark)
  target_compile_definitions(bench_fabl PRIVATE
    FABL_DATASETS_DIR="${FABL_DATASETS_DIR}" FABL_CONFIG_SOURCE_DIR="${FABL_CONFIG_SOURCE_DIR}")
  install(TARGETS bench_fabl RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/fabl_core)
  # Not a speed benchmark: what quantized weights do to decisions on real recordings (BENCHMARKS.md).
  add_executable(stream_agreement bench/stream_agreement.cpp)
  target_link_libraries(stream_agreement PRIVATE fabl_core CLI11::CLI11 fmt::fmt)
  install(TARGETS stream_agreement RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/fabl_core)
endif()
