cmake_minimum_required(VERSION 3.16)
project(fabl_core VERSION 0.1.0 LANGUAGES CXX)

# Off by default: a package is built on one machine and run on a robot's CPU. The hot kernels dispatch at
# run time (src/common/cpu_dispatch.hpp), so the portable build needs no native flags to meet its goals.
option(FABL_NATIVE "Compile this project's targets for this machine's CPU (-march=native; never exported)" OFF)
option(FABL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BUILD_TESTING "Build the unit tests" ON)
# libFuzzer targets of every parser of outside input (fuzz/); clang only. scripts/fuzz.sh builds the
# workspace with clang, the sanitizers and fuzzer coverage, and runs them.
option(FABL_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(FABL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(FABL_NATIVE)
  # For every target of this project (library, tools, tests, benchmarks), never in the exported interface.
  # All of them at once, because Eigen's templates are instantiated on both sides of the library's
  # boundary and must agree on vector width and alignment; a package built against such a library must
  # use the same flag. Off, the build runs on any x86-64 and the hot loops still dispatch at run time.
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)   # the solver's threads over classes
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The library: what a node links. Skeletons and layouts, features, learning, models and their files,
# streaming recognition; Eigen and yaml-cpp only.
add_library(fabl_core
  src/common/column_products.cpp
  src/features/group_structure.cpp
  src/features/histogram_features.cpp
  src/features/pyramid_features.cpp
  src/learning/fabl_solver.cpp
  src/learning/irls_forms.cpp
  src/learning/training.cpp
  src/model/fabl_model.cpp
  src/model/model_io.cpp
  src/skeleton/joint_layout.cpp
  src/skeleton/skeleton_sequence.cpp
  src/streaming/extremes_queue.cpp
  src/streaming/incremental_histograms.cpp
  src/streaming/incremental_pyramid.cpp
  src/streaming/streaming_recognizer.cpp
)
add_library(fabl_core::fabl_core ALIAS fabl_core)
# The streaming recogniser's score updates take 1/sqrt of ~150 values per frame, its pyramid windows
# ~1400 square roots per decision, and the products reduce in many lanes: without errno and FP-exception
# semantics (neither is used there) the compiler vectorises those loops; both flags leave every rounded
# result unchanged.
set_source_files_properties(src/streaming/extremes_queue.cpp src/streaming/incremental_histograms.cpp src/streaming/incremental_pyramid.cpp
  src/common/column_products.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")

# The offline tools on top of it: data-set readers, evaluation (cross-validation, selection), SVG reports,
# synthetic people. What the fabl CLI, the replay tool and the tests use; no node needs it.
add_library(fabl_tools
  tools/datasets/baxter_reader.cpp
  tools/datasets/cad60_reader.cpp
  tools/datasets/dataset.cpp
  tools/datasets/generic_reader.cpp
  tools/datasets/msr_reader.cpp
  tools/datasets/utkinect_reader.cpp
  tools/evaluation/evaluation.cpp
  tools/evaluation/selection.cpp
  tools/reports/report_svg.cpp
  tools/synthetic/synthetic_gestures.cpp
)
add_library(fabl_core::fabl_tools ALIAS fabl_tools)

foreach(lib fabl_core fabl_tools)
  target_compile_features(${lib} PUBLIC cxx_std_17)
  target_include_directories(${lib} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_compile_options(${lib} PRIVATE -Wall -Wextra -Wpedantic)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()
# Internal headers: src/<concern>/*.hpp of the library, tools/<concern>/*.hpp of the tools (which also use
# the library's header-only helpers, such as src/common/parallel_for.hpp).
target_include_directories(fabl_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(fabl_tools PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tools ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fabl_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp Threads::Threads)
target_link_libraries(fabl_tools PUBLIC fabl_core)

if(FABL_SANITIZE)
  foreach(lib fabl_core fabl_tools)
    target_compile_options(${lib} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${lib} PUBLIC -fsanitize=address,undefined)
  endforeach()
endif()

# The package's own configuration: the shipped layouts (the workspace's config/layouts links here). The
# installed tool finds them in share/fabl_core/layouts, a tool run from the build tree here.
set(FABL_CONFIG_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/config)
set(FABL_SHARE_DIR share/fabl_core)

add_executable(fabl
  tools/cli/fabl_main.cpp
  tools/cli/cli_common.cpp
  tools/cli/cli_eval.cpp
  tools/cli/cli_predict.cpp
  tools/cli/cli_synth.cpp
  tools/cli/cli_train.cpp
  tools/cli/json_report.cpp
  tools/cli/report.cpp
)
target_link_libraries(fabl PRIVATE fabl_tools CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_options(fabl PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(fabl PRIVATE
  FABL_CONFIG_SOURCE_DIR="${FABL_CONFIG_SOURCE_DIR}"
  FABL_SHARE_DIR="${FABL_SHARE_DIR}"
  FABL_VERSION="${PROJECT_VERSION}")

include(GNUInstallDirs)
install(TARGETS fabl_core fabl_tools EXPORT fabl_coreTargets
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
  cmake/fabl_fuzz_targets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fabl_core)

# Real data sets live outside the repository; tests and benchmarks that need them skip without them.
set(FABL_DATASETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../shared/datasets CACHE PATH "Folder with the real data sets")
# Inputs that fuzzing found to break the parsers; read by path where present (never copied here).
set(FABL_FUZZ_FINDINGS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../shared/fuzz_findings CACHE PATH "Folder of the fuzz findings")

if(FABL_FUZZ)
  include(cmake/fabl_fuzz_targets.cmake)
  fabl_fuzz_targets(fabl_tools model_file layout_file baxter_reader msr_reader cad60_reader generic_sequence generic_manifest)
endif()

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
    test_streaming_pyramid
    test_untrusted_inputs
    test_pyramid_features
    test_msr_reader
    test_utkinect_reader
    test_dataset_readers
    test_body_part_selection
    test_mirror_augmentation
  )
  foreach(t ${FABL_TESTS})
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE fabl_tools GTest::gtest GTest::gtest_main)
    target_compile_options(${t} PRIVATE -Wall -Wextra)
    target_compile_definitions(${t} PRIVATE FABL_CONFIG_SOURCE_DIR="${FABL_CONFIG_SOURCE_DIR}"
      FABL_FUZZ_FINDINGS_DIR="${FABL_FUZZ_FINDINGS_DIR}")
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
  endforeach()
  # A test of an internal piece of the library, so it sees its sources' headers.
  add_executable(test_extremes_queue test/test_extremes_queue.cpp)
  target_link_libraries(test_extremes_queue PRIVATE fabl_core GTest::gtest GTest::gtest_main)
  target_include_directories(test_extremes_queue PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(test_extremes_queue PRIVATE -Wall -Wextra)
  gtest_discover_tests(test_extremes_queue DISCOVERY_TIMEOUT 60)
endif()

if(FABL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_fabl bench/bench_fabl.cpp)
  target_link_libraries(bench_fabl PRIVATE fabl_tools benchmark::benchmark)
  target_compile_definitions(bench_fabl PRIVATE
    FABL_DATASETS_DIR="${FABL_DATASETS_DIR}" FABL_CONFIG_SOURCE_DIR="${FABL_CONFIG_SOURCE_DIR}")
  add_executable(bench_training_scale bench/bench_training_scale.cpp)
  target_link_libraries(bench_training_scale PRIVATE fabl_core)
  install(TARGETS bench_fabl bench_training_scale RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/fabl_core)
endif()
