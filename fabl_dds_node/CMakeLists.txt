cmake_minimum_required(VERSION 3.16)
project(fabl_dds_node VERSION 0.1.0 LANGUAGES C CXX)   # C: the Cyclone types of the interop test

option(BUILD_TESTING "Build the tests" ON)
option(FABL_BUILD_BENCHMARKS "Build the benchmark programs" ON)

find_package(fabl_core REQUIRED)
find_package(fabl_idl REQUIRED)
find_package(fastrtps REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)

# rosbag2 bags (sqlite3 and MCAP), without DDS: messages stay serialized.
add_library(fabl_rosbag2
  src/rosbag2/bag_reader.cpp
  src/rosbag2/bag_writer.cpp
  src/rosbag2/metadata_yaml.cpp
  src/rosbag2/mcap_reader.cpp
  src/rosbag2/mcap_writer.cpp
  src/rosbag2/sqlite3_storage.cpp
)
add_library(fabl_dds_node::fabl_rosbag2 ALIAS fabl_rosbag2)
target_compile_features(fabl_rosbag2 PUBLIC cxx_std_17)
target_include_directories(fabl_rosbag2 PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(fabl_rosbag2 PRIVATE yaml-cpp SQLite::SQLite3 PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)
target_compile_options(fabl_rosbag2 PRIVATE -Wall -Wextra -Wpedantic)

add_library(fabl_dds_node_lib
  src/conversions.cpp
  src/input_counters.cpp
  src/log_text.cpp
  src/node_config.cpp
  src/dds_participant.cpp
  src/participant_setup.cpp
  src/recognizer_node.cpp
  src/ros_arguments.cpp
  src/ros_graph.cpp
  src/markers_svg.cpp
  src/message_types.cpp
  src/replay_output.cpp
  src/rviz_markers.cpp
  src/tracker_input.cpp
)
add_library(fabl_dds_node::fabl_dds_node_lib ALIAS fabl_dds_node_lib)
target_compile_features(fabl_dds_node_lib PUBLIC cxx_std_17)
target_include_directories(fabl_dds_node_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(fabl_dds_node_lib PUBLIC fabl_core::fabl_core fabl_idl::fabl_idl fastrtps PRIVATE yaml-cpp)
target_compile_options(fabl_dds_node_lib PRIVATE -Wall -Wextra -Wpedantic)
# The trackers' layouts (azure_kinect_32, openni15) as fabl_core installs them.
target_compile_definitions(fabl_dds_node_lib PRIVATE FABL_LAYOUTS_DIR="${fabl_core_LAYOUTS_DIR}")

add_executable(fabl_dds_node src/node_main.cpp)
target_link_libraries(fabl_dds_node PRIVATE fabl_dds_node_lib CLI11::CLI11)
add_executable(fabl_replay src/replay_main.cpp)
# The replay tool reads recordings with fabl_core's data-set readers; the node itself links the library only.
target_link_libraries(fabl_replay PRIVATE fabl_bag_tools fabl_core::fabl_tools CLI11::CLI11)
# What the bag tools share: a bag's skeleton topic, converted.
add_library(fabl_bag_tools STATIC src/bag_recorder.cpp src/bag_skeletons.cpp)
target_link_libraries(fabl_bag_tools PUBLIC fabl_dds_node_lib fabl_rosbag2)
target_compile_options(fabl_bag_tools PRIVATE -Wall -Wextra -Wpedantic)
add_executable(fabl_label src/label_main.cpp)
target_link_libraries(fabl_label PRIVATE fabl_bag_tools CLI11::CLI11)
add_executable(fabl_render_markers src/render_markers_main.cpp)
target_link_libraries(fabl_render_markers PRIVATE fabl_bag_tools CLI11::CLI11)
add_executable(fabl_record src/record_main.cpp)
target_link_libraries(fabl_record PRIVATE fabl_bag_tools CLI11::CLI11)

include(GNUInstallDirs)
install(TARGETS fabl_dds_node fabl_replay fabl_record fabl_label fabl_render_markers RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS fabl_dds_node_lib EXPORT fabl_dds_nodeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# So that sibling packages (fabl_baxter_bridge) reuse the participant setup and conversions.
install(EXPORT fabl_dds_nodeTargets NAMESPACE fabl_dds_node:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fabl_dds_node)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fabl_dds_nodeConfig.cmake
  "include(CMakeFindDependencyMacro)\nfind_dependency(fabl_core)\nfind_dependency(fabl_idl)\nfind_dependency(fastrtps)\nfind_dependency(yaml-cpp)\n"
  "include(\"\${CMAKE_CURRENT_LIST_DIR}/fabl_dds_nodeTargets.cmake\")\n")
include(CMakePackageConfigHelpers)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fabl_dds_nodeConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fabl_dds_nodeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/fabl_dds_nodeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fabl_dds_node)
# The rosbag2 library serves this package's tools only and is not exported; its headers stay here too.
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN rosbag2 EXCLUDE)
install(FILES config/fabl_dds_node.yaml DESTINATION share/${PROJECT_NAME}/config)   # its own; config/ at the root links here

if(FABL_BUILD_BENCHMARKS)
  set(FABL_DATASETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../shared/datasets CACHE PATH "Folder with the real data sets")
  add_executable(bench_dds bench/bench_dds_main.cpp bench/bench_dds_support.cpp bench/bench_dds_latency.cpp bench/bench_dds_soak.cpp
    bench/bench_dds_secure.cpp)
  target_link_libraries(bench_dds PRIVATE fabl_dds_node_lib fabl_core::fabl_tools)
  target_compile_definitions(bench_dds PRIVATE FABL_DDS_NODE_EXECUTABLE="$<TARGET_FILE:fabl_dds_node>"
    FABL_DATASETS_DIR="${FABL_DATASETS_DIR}" FABL_LAYOUTS_DIR="${fabl_core_LAYOUTS_DIR}"
    FABL_CREATE_KEYSTORE="${CMAKE_CURRENT_SOURCE_DIR}/../scripts/create_keystore.sh")
  install(TARGETS bench_dds RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/${PROJECT_NAME})
endif()

# libFuzzer targets of the parsers of outside input (fuzz/; clang only): scripts/fuzz.sh builds and runs them.
option(FABL_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(FABL_FUZZ)
  fabl_fuzz_targets(fabl_dds_node_lib node_params skeleton_message tracker_messages)   # from fabl_core's package
  fabl_fuzz_targets(fabl_rosbag2 mcap_file)
endif()

if(BUILD_TESTING)
  include(CTest)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(t test_node_config test_conversions test_recognizer_node test_recognizer_node_faults test_ros_arguments test_participant_setup
      test_security test_rosbag2 test_tracker_input test_tracker_node)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE fabl_dds_node_lib fabl_bag_tools fabl_core::fabl_tools GTest::gtest GTest::gtest_main)
    target_compile_definitions(${t} PRIVATE FABL_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config"
      FABL_FUZZ_FINDINGS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../shared/fuzz_findings"
      FABL_CREATE_KEYSTORE="${CMAKE_CURRENT_SOURCE_DIR}/../scripts/create_keystore.sh"
      FABL_ROS2_BAGS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../shared/ros2_bags"
      FABL_LAYOUTS_DIR="${fabl_core_LAYOUTS_DIR}")
    # Every participant in the tests stays on 127.0.0.1 (Jazzy's variable here, Humble's in the other tests).
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST")
  endforeach()
  # fabl_replay --hold as a user runs it: the frames it publishes.
  add_test(NAME replay_hold COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/replay_hold.sh $<TARGET_FILE:fabl_replay>)

  target_link_libraries(test_rosbag2 PRIVATE SQLite::SQLite3 yaml-cpp)

  # Cyclone DDS side of the interoperability test: C types by idlc from the same IDL (no type
  # information, so that matching is by ROS 2 type name as with Fast DDS).
  find_package(CycloneDDS REQUIRED)
  set(cyclone_gen ${CMAKE_CURRENT_BINARY_DIR}/cyclone_types)
  fabl_idl_cyclone_types(cyclone_sources ${cyclone_gen} builtin_interfaces/msg/Time std_msgs/msg/Header
    fabl_idl/msg/Skeleton fabl_idl/msg/SkeletonArray fabl_idl/msg/Behavior)
  add_executable(test_cyclone_interop test/test_cyclone_interop.cpp ${cyclone_sources})
  target_include_directories(test_cyclone_interop PRIVATE ${cyclone_gen} ${CMAKE_CURRENT_SOURCE_DIR}/include)   # testing/test_domain.hpp
  target_link_libraries(test_cyclone_interop PRIVATE fabl_core::fabl_tools CycloneDDS::ddsc GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_cyclone_interop PRIVATE FABL_DDS_NODE_EXECUTABLE="$<TARGET_FILE:fabl_dds_node>")
  add_dependencies(test_cyclone_interop fabl_dds_node)
  gtest_discover_tests(test_cyclone_interop DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "ROS_LOCALHOST_ONLY=1")
endif()
