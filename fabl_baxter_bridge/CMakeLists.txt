cmake_minimum_required(VERSION 3.16)
project(fabl_baxter_bridge VERSION 0.1.0 LANGUAGES CXX)
# The bridge's pure core (task files, the trigger state machine, arm trajectories) and the DDS node that
# publishes Baxter's JointCommand / EndEffectorCommand.

option(BUILD_TESTING "Build the tests" ON)
find_package(fabl_core REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fabl_idl REQUIRED)
find_package(fabl_dds_node REQUIRED)
find_package(CLI11 REQUIRED)

add_library(fabl_baxter_bridge_core
  src/arm_trajectory.cpp
  src/baxter_limits.cpp
  src/simulated_arm.cpp
  src/task.cpp
  src/task_state_machine.cpp
)
add_library(fabl_baxter_bridge::core ALIAS fabl_baxter_bridge_core)
target_compile_features(fabl_baxter_bridge_core PUBLIC cxx_std_17)
target_include_directories(fabl_baxter_bridge_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(fabl_baxter_bridge_core PUBLIC fabl_core::fabl_core PRIVATE yaml-cpp)
target_compile_options(fabl_baxter_bridge_core PRIVATE -Wall -Wextra -Wpedantic)

add_library(fabl_baxter_bridge_node_lib src/bridge_node.cpp src/baxter_sim_node.cpp)
target_link_libraries(fabl_baxter_bridge_node_lib PUBLIC fabl_baxter_bridge_core fabl_dds_node::fabl_dds_node_lib fabl_idl::fabl_idl)
target_compile_options(fabl_baxter_bridge_node_lib PRIVATE -Wall -Wextra -Wpedantic)
add_executable(fabl_baxter_bridge src/bridge_main.cpp)
target_link_libraries(fabl_baxter_bridge PRIVATE fabl_baxter_bridge_node_lib CLI11::CLI11)

include(GNUInstallDirs)
add_executable(fabl_baxter_sim src/baxter_sim_main.cpp)
target_link_libraries(fabl_baxter_sim PRIVATE fabl_baxter_bridge_node_lib CLI11::CLI11)
install(TARGETS fabl_baxter_bridge fabl_baxter_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS fabl_baxter_bridge_core fabl_baxter_bridge_node_lib EXPORT fabl_baxter_bridgeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT fabl_baxter_bridgeTargets NAMESPACE fabl_baxter_bridge:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/${PROJECT_NAME})
include(CMakePackageConfigHelpers)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fabl_baxter_bridgeConfig.cmake
  "include(CMakeFindDependencyMacro)\nfind_dependency(fabl_core)\nfind_dependency(fabl_idl)\nfind_dependency(fabl_dds_node)\nfind_dependency(yaml-cpp)\n"
  "include(\"\${CMAKE_CURRENT_LIST_DIR}/fabl_baxter_bridgeTargets.cmake\")\n")
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fabl_baxter_bridgeConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fabl_baxter_bridgeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/fabl_baxter_bridgeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/${PROJECT_NAME})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES config/serving_drinks.yaml DESTINATION share/${PROJECT_NAME}/config)   # its own; config/ at the root links here

# libFuzzer targets of the parsers of outside input (fuzz/; clang only): scripts/fuzz.sh builds and runs them.
option(FABL_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(FABL_FUZZ)
  fabl_fuzz_targets(fabl_baxter_bridge_core task_file)   # from fabl_core's package
endif()

if(BUILD_TESTING)
  include(CTest)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(t test_task test_task_state_machine test_arm_trajectory test_simulated_arm)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE fabl_baxter_bridge_core GTest::gtest GTest::gtest_main)
    target_compile_definitions(${t} PRIVATE FABL_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config"
      FABL_FUZZ_FINDINGS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../shared/fuzz_findings")
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
  endforeach()
  foreach(t test_bridge_node test_closed_loop)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE fabl_baxter_bridge_node_lib GTest::gtest GTest::gtest_main)
    target_compile_definitions(${t} PRIVATE FABL_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
    # One at a time: each test's domain is picked from its pid, and two on one domain would hear each other.
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "ROS_LOCALHOST_ONLY=1" RUN_SERIAL TRUE)
  endforeach()
endif()
