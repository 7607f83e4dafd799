# A project of a user's: finds the installed packages by find_package and links their targets, nothing
# else. Built and run by the consumer_project test (test/CMakeLists.txt).
cmake_minimum_required(VERSION 3.16)
project(fabl_consumer LANGUAGES CXX)

find_package(fabl_core 0.1 REQUIRED)
find_package(fabl_dds_node 0.1 REQUIRED)
find_package(fabl_baxter_bridge 0.1 REQUIRED)

# The library alone: what a node of the user's own links.
add_executable(classify_one classify_one.cpp)
target_link_libraries(classify_one PRIVATE fabl_core::fabl_core)
# With the offline tools.
add_executable(read_and_train read_and_train.cpp)
target_link_libraries(read_and_train PRIVATE fabl_core::fabl_tools)
# The node's library (participant set-up, conversions) and the bridge's core.
add_executable(convert_and_plan convert_and_plan.cpp)
target_link_libraries(convert_and_plan PRIVATE fabl_dds_node::fabl_dds_node_lib fabl_baxter_bridge::fabl_baxter_bridge_core)
