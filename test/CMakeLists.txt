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
