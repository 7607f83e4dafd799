cmake_minimum_required(VERSION 3.16)
project(fabl_workspace_tests LANGUAGES CXX)
# Tests the installed command-line tool as a user runs it: exit codes, --json output, error messages.

find_package(fabl_core REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
option(BUILD_TESTING "Build the tests" ON)

if(BUILD_TESTING)
  include(CTest)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(test_fabl_cli test_fabl_cli.cpp)
  target_compile_features(test_fabl_cli PRIVATE cxx_std_17)
  target_compile_options(test_fabl_cli PRIVATE -Wall -Wextra -Wpedantic)
  target_link_libraries(test_fabl_cli PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_fabl_cli PRIVATE FABL_EXECUTABLE="$<TARGET_FILE:fabl_core::fabl>")
  gtest_discover_tests(test_fabl_cli DISCOVERY_TIMEOUT 60)
endif()

# Nothing to install but the manifest; colcon warns about packages without an install step.
install(FILES package.xml DESTINATION share/${PROJECT_NAME})

# The end-to-end demo as a test: synthetic people, fabl_dds_node, fabl_baxter_bridge and a replayed session;
# passes only if the serving-drinks task completes in order. Uses the installed workspace (colcon test runs
# after colcon build), all traffic on 127.0.0.1.
if(BUILD_TESTING)
  add_test(NAME end_to_end_demo COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/../scripts/run_demo.sh)
  set_tests_properties(end_to_end_demo PROPERTIES TIMEOUT 300
    ENVIRONMENT "FABL_DEMO_NO_BUILD=1;ROS_LOCALHOST_ONLY=1;ROS_DOMAIN_ID=91")
  # The same under DDS-Security (a fresh keystore, every executable in its enclave, Enforce).
  add_test(NAME end_to_end_demo_secure COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/../scripts/run_demo.sh --secure)
  set_tests_properties(end_to_end_demo_secure PROPERTIES TIMEOUT 300
    ENVIRONMENT "FABL_DEMO_NO_BUILD=1;ROS_LOCALHOST_ONLY=1;ROS_DOMAIN_ID=93")
  # The same with the recogniser inside the bridge's process (fabl_baxter_bridge --recognizer).
  add_test(NAME end_to_end_demo_composed COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/../scripts/run_demo.sh)
  set_tests_properties(end_to_end_demo_composed PROPERTIES TIMEOUT 300
    ENVIRONMENT "FABL_DEMO_NO_BUILD=1;FABL_DEMO_COMPOSED=1;ROS_LOCALHOST_ONLY=1;ROS_DOMAIN_ID=92")
  # The same chain on the real Baxter recordings (subject 2 replayed, standing still 4 s after each gesture);
  # skipped when ../shared/datasets is absent.
  set(FABL_DEMO_DATASETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../shared/datasets)
  add_test(NAME end_to_end_demo_baxter_data COMMAND bash -c
    "[ -d \"$1/baxter_fabl\" ] || { echo \"skipped: no Baxter data in $1/baxter_fabl\"; exit 77; }; exec bash \"$0\" --baxter-data \"$1\""
    ${CMAKE_CURRENT_SOURCE_DIR}/../scripts/run_demo.sh ${FABL_DEMO_DATASETS_DIR})
  set_tests_properties(end_to_end_demo_baxter_data PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
    ENVIRONMENT "FABL_DEMO_NO_BUILD=1;ROS_LOCALHOST_ONLY=1;ROS_DOMAIN_ID=94")
endif()

# The README's walk-through of teaching new gestures, the block itself: record -> label -> train -> reload ->
# recognised, with the installed executables.
if(BUILD_TESTING)
  add_test(NAME readme_walkthrough COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_walkthrough.sh)
  set_tests_properties(readme_walkthrough PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# A user's CMake project (test/consumer) built against the installed packages by find_package alone.
if(BUILD_TESTING)
  get_filename_component(FABL_INSTALL_ROOT "${fabl_core_DIR}/../../../.." ABSOLUTE)
  add_test(NAME consumer_project COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_project.sh ${FABL_INSTALL_ROOT})
  set_tests_properties(consumer_project PROPERTIES TIMEOUT 600)
endif()

# The default build on an older CPU (qemu -cpu Westmere, no AVX) and no -march=native in installed files.
if(BUILD_TESTING)
  set(FABL_DATASETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../shared/datasets CACHE PATH "Folder with the real data sets")
  add_test(NAME portable_cpu COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/portable_cpu.sh ${FABL_INSTALL_ROOT} ${FABL_DATASETS_DIR})
  set_tests_properties(portable_cpu PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()

# The ROS 2 graph as an independent participant sees it: Cyclone DDS (C types by idlc from fabl_idl's
# IDL of rmw_dds_common) reads ros_discovery_info and the built-in endpoint topics while fabl_dds_node,
# fabl_replay and fabl_baxter_bridge run as processes.
if(BUILD_TESTING)
  enable_language(C)
  find_package(fabl_idl REQUIRED)
  find_package(CycloneDDS REQUIRED)
  set(cyclone_gen ${CMAKE_CURRENT_BINARY_DIR}/cyclone_types)
  fabl_idl_cyclone_types(cyclone_sources ${cyclone_gen}
    rmw_dds_common/msg/Gid rmw_dds_common/msg/NodeEntitiesInfo rmw_dds_common/msg/ParticipantEntitiesInfo)
  add_executable(test_ros_graph test_ros_graph.cpp ${cyclone_sources})
  target_compile_features(test_ros_graph PRIVATE cxx_std_17)
  # The header-only fabl_dds_node/testing/test_domain.hpp only: this test links none of the project's code.
  target_include_directories(test_ros_graph PRIVATE ${cyclone_gen}
    $<TARGET_PROPERTY:fabl_dds_node::fabl_dds_node_lib,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(test_ros_graph PRIVATE CycloneDDS::ddsc GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_ros_graph PRIVATE
    FABL_INSTALL_ROOT="${FABL_INSTALL_ROOT}" FABL_TASK_FILE="${FABL_INSTALL_ROOT}/fabl_baxter_bridge/share/fabl_baxter_bridge/config/serving_drinks.yaml"
    FABL_ROS_GID_SIZE=${fabl_idl_ROS_GID_SIZE})
  gtest_discover_tests(test_ros_graph DISCOVERY_TIMEOUT 60)
endif()

# Faults survived by processes: fabl_dds_node and fabl_baxter_bridge killed (SIGKILL) and restarted mid-task,
# a skeleton source killed beside another; the test is the camera and the robot's side of the wire.
if(BUILD_TESTING)
  find_package(fabl_dds_node REQUIRED)
  find_package(fabl_baxter_bridge REQUIRED)
  add_executable(test_faults test_faults.cpp)
  target_compile_features(test_faults PRIVATE cxx_std_17)
  target_compile_options(test_faults PRIVATE -Wall -Wextra -Wpedantic)
  target_link_libraries(test_faults PRIVATE fabl_dds_node::fabl_dds_node_lib fabl_baxter_bridge::fabl_baxter_bridge_core
    fabl_core::fabl_tools GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_faults PRIVATE FABL_INSTALL_ROOT="${FABL_INSTALL_ROOT}"
    FABL_EXECUTABLE="$<TARGET_FILE:fabl_core::fabl>")
  # One at a time: each runs processes at the camera's real 30 Hz, and a domain of its own.
  gtest_discover_tests(test_faults DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# Only the recogniser may move the arm: the secure chain as processes, intruders without credentials on
# plain Fast DDS and plain Cyclone DDS (its C types in a library of their own: their headers share names
# with Fast DDS's).
if(BUILD_TESTING)
  set(cyclone_intruder_gen ${CMAKE_CURRENT_BINARY_DIR}/cyclone_intruder_types)
  fabl_idl_cyclone_types(cyclone_intruder_sources ${cyclone_intruder_gen} builtin_interfaces/msg/Time
    std_msgs/msg/Header fabl_idl/msg/Behavior fabl_idl/msg/BridgeCommand)
  add_library(cyclone_intruder STATIC cyclone_intruder.cpp ${cyclone_intruder_sources})
  target_include_directories(cyclone_intruder PRIVATE ${cyclone_intruder_gen})
  target_link_libraries(cyclone_intruder PUBLIC CycloneDDS::ddsc)
  target_compile_features(cyclone_intruder PRIVATE cxx_std_17)
  add_executable(test_secure_chain test_secure_chain.cpp)
  target_compile_features(test_secure_chain PRIVATE cxx_std_17)
  target_link_libraries(test_secure_chain PRIVATE cyclone_intruder fabl_dds_node::fabl_dds_node_lib fabl_core::fabl_tools
    GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_secure_chain PRIVATE FABL_INSTALL_ROOT="${FABL_INSTALL_ROOT}"
    FABL_EXECUTABLE="$<TARGET_FILE:fabl_core::fabl>"
    FABL_CREATE_KEYSTORE="${CMAKE_CURRENT_SOURCE_DIR}/../scripts/create_keystore.sh")
  gtest_discover_tests(test_secure_chain DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# The demo across three hosts (network namespaces joined by a virtual LAN; needs root, as CI runs), with
# ordinary multicast discovery and with a Fast DDS discovery server and multicast off.
if(BUILD_TESTING)
  foreach(mode subnet discovery_server)
    add_test(NAME multi_host_${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/multi_host.sh ${mode})
    set_tests_properties(multi_host_${mode} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
  endforeach()
endif()

