cmake_minimum_required(VERSION 3.16)
project(fabl_idl VERSION 0.1.0 LANGUAGES CXX)
# The FABL messages, written as ROS 2 interface files (msg/*.msg). Without ROS 2, ROS 2's own translator
# (rosidl-tools) turns them into IDL and fastddsgen -typeros2 into Fast DDS types named as ROS 2 names them
# (fabl_idl::msg::dds_::Skeleton_), all inside the build tree.

set(FABL_MESSAGES Skeleton SkeletonArray Behavior RecognizerStatistics BridgeStatus BridgeCommand)
# Baxter's own messages (baxter_core_msgs), restated from its SDK for builds without it.
set(BAXTER_MESSAGES JointCommand EndEffectorCommand)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(ROSIDL_EXECUTABLE rosidl REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(IDL_RAW_DIR ${CMAKE_CURRENT_BINARY_DIR}/idl_raw)      # the translator's output, as it wrote it
set(IDL_DIR ${CMAKE_CURRENT_BINARY_DIR}/idl)              # the same with include guards
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)        # C++ from fastddsgen: include root
set(WORK_DIR ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_work)

set(generated_sources "")
set(generated_headers "")
set(all_idl "")
set(message_files "")   # pkg/msg/Type=path of every message, for the definitions that bags carry

# fabl_generate(<package> <message> <package source dir> <include dirs...>)
function(fabl_generate pkg msg src_dir)
  set(include_args "")
  foreach(inc ${ARGN})
    list(APPEND include_args -I ${inc})
  endforeach()
  set(raw ${IDL_RAW_DIR}/${pkg}/msg/${msg}.idl)
  set(idl ${IDL_DIR}/${pkg}/msg/${msg}.idl)
  string(TOUPPER "${pkg}__msg__${msg}__IDL" guard)
  add_custom_command(OUTPUT ${raw}
    COMMAND ${ROSIDL_EXECUTABLE} translate --to idl -o ${IDL_RAW_DIR}/${pkg} ${include_args} ${pkg} ${src_dir}:msg/${msg}.msg
    DEPENDS ${src_dir}/msg/${msg}.msg
    COMMENT "rosidl translate ${pkg}/msg/${msg}.msg"
    VERBATIM)
  add_custom_command(OUTPUT ${idl}
    COMMAND ${CMAKE_COMMAND} -DIN=${raw} -DOUT=${idl} -DGUARD=${guard} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/guard_idl.cmake
    DEPENDS ${raw} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/guard_idl.cmake
    VERBATIM)
  # fastddsgen also writes the types of every included IDL; each message gets its own work folder so that
  # parallel runs never write the same file, and only the message's own four files are kept.
  set(work ${WORK_DIR}/${pkg}_${msg})
  set(out ${GEN_DIR}/${pkg}/msg)
  set(own ${out}/${msg}.h ${out}/${msg}.cxx ${out}/${msg}PubSubTypes.h ${out}/${msg}PubSubTypes.cxx)
  add_custom_command(OUTPUT ${own}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${work}/tmp ${out}
    COMMAND ${FASTDDSGEN_EXECUTABLE} -typeros2 -cs -replace -t ${work}/tmp -I ${IDL_DIR} -d ${work} ${idl}
    COMMAND ${CMAKE_COMMAND} -E copy ${work}/${msg}.h ${work}/${msg}.cxx ${work}/${msg}PubSubTypes.h ${work}/${msg}PubSubTypes.cxx ${out}
    DEPENDS ${idl} ${all_idl}
    COMMENT "fastddsgen ${pkg}/msg/${msg}.idl"
    VERBATIM)
  set(generated_sources ${generated_sources} ${out}/${msg}.cxx ${out}/${msg}PubSubTypes.cxx PARENT_SCOPE)
  set(generated_headers ${generated_headers} ${out}/${msg}.h ${out}/${msg}PubSubTypes.h PARENT_SCOPE)
  set(all_idl ${all_idl} ${idl} PARENT_SCOPE)
  set(message_files ${message_files} "${pkg}/msg/${msg}=${src_dir}/msg/${msg}.msg" PARENT_SCOPE)
endfunction()

set(deps ${CMAKE_CURRENT_SOURCE_DIR}/ros2_deps)
fabl_generate(builtin_interfaces Time ${deps}/builtin_interfaces)
fabl_generate(std_msgs Header ${deps}/std_msgs ${deps}/builtin_interfaces)
foreach(m ${FABL_MESSAGES})
  fabl_generate(fabl_idl ${m} ${CMAKE_CURRENT_SOURCE_DIR} ${deps}/std_msgs ${deps}/builtin_interfaces)
endforeach()
foreach(m ${BAXTER_MESSAGES})
  fabl_generate(baxter_core_msgs ${m} ${deps}/baxter_core_msgs)
endforeach()
# What a robot publishes of its joints (Baxter on /robot/joint_states; fabl_baxter_sim too), as ROS 2 defines it.
fabl_generate(sensor_msgs JointState ${deps}/sensor_msgs ${deps}/std_msgs ${deps}/builtin_interfaces)
# What trackers publish and RViz draws (ros2/common_interfaces, ros2/geometry2): the Azure Kinect driver's
# MarkerArray of body joints, OpenNI-style skeletons on /tf, and the node's own markers for RViz.
# std_msgs/String is what the rosbag2 test bags hold.
fabl_generate(builtin_interfaces Duration ${deps}/builtin_interfaces)
foreach(m String ColorRGBA)
  fabl_generate(std_msgs ${m} ${deps}/std_msgs)
endforeach()
foreach(m Point Vector3 Quaternion Pose Transform TransformStamped)
  fabl_generate(geometry_msgs ${m} ${deps}/geometry_msgs ${deps}/std_msgs ${deps}/builtin_interfaces)
endforeach()
fabl_generate(tf2_msgs TFMessage ${deps}/tf2_msgs ${deps}/geometry_msgs ${deps}/std_msgs ${deps}/builtin_interfaces)
fabl_generate(sensor_msgs CompressedImage ${deps}/sensor_msgs ${deps}/std_msgs ${deps}/builtin_interfaces)
foreach(m UVCoordinate MeshFile Marker MarkerArray)
  fabl_generate(visualization_msgs ${m} ${deps}/visualization_msgs ${deps}/geometry_msgs ${deps}/std_msgs
    ${deps}/builtin_interfaces ${deps}/sensor_msgs)
endforeach()
# ROS 2's graph messages (rmw_dds_common), so that this workspace's executables appear in `ros2 node list`.
# Gid's size differs between distributions: 16 bytes from Iron on (the default, Jazzy), 24 in Humble.
set(FABL_ROS_GID_SIZE 16 CACHE STRING "Bytes of rmw_dds_common/msg/Gid: 16 (Iron, Jazzy and later) or 24 (Humble)")
set_property(CACHE FABL_ROS_GID_SIZE PROPERTY STRINGS 16 24)
if(NOT FABL_ROS_GID_SIZE MATCHES "^(16|24)$")
  message(FATAL_ERROR "FABL_ROS_GID_SIZE=${FABL_ROS_GID_SIZE}: expected 16 (Iron, Jazzy) or 24 (Humble)")
endif()
set(rmw_src ${CMAKE_CURRENT_BINARY_DIR}/rmw_dds_common_msg)
configure_file(${deps}/rmw_dds_common/msg/Gid.msg.in ${rmw_src}/msg/Gid.msg @ONLY)
foreach(m NodeEntitiesInfo ParticipantEntitiesInfo)
  configure_file(${deps}/rmw_dds_common/msg/${m}.msg ${rmw_src}/msg/${m}.msg COPYONLY)
endforeach()
foreach(m Gid NodeEntitiesInfo ParticipantEntitiesInfo)
  fabl_generate(rmw_dds_common ${m} ${rmw_src})
endforeach()

# The text of every .msg, compiled in: rosbag2 stores each topic's definition (its .msg and those it uses)
# in the bag, and tools that decode bags without the types installed read it from there.
set(texts_cpp ${GEN_DIR}/fabl_idl/message_texts.cpp)
set(texts "")
foreach(entry ${message_files})
  string(REGEX MATCH "^[^=]+" type "${entry}")
  string(REGEX REPLACE "^[^=]+=" "" file "${entry}")
  file(READ ${file} text)
  string(APPEND texts "  {\"${type}\", R\"fabl_msg(${text})fabl_msg\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
endforeach()
file(CONFIGURE OUTPUT ${texts_cpp} CONTENT "// Generated by fabl_idl/CMakeLists.txt from the .msg files: do not edit.
#include \"fabl_idl/message_definitions.hpp\"

namespace fabl_idl::detail
{
const MessageText kMessageTexts[] = {
${texts}};
const std::size_t kMessageTextCount = sizeof(kMessageTexts) / sizeof(kMessageTexts[0]);
}  // namespace fabl_idl::detail
" @ONLY)

add_library(fabl_idl ${generated_sources} ${texts_cpp} src/message_definitions.cpp)
add_library(fabl_idl::fabl_idl ALIAS fabl_idl)
target_compile_features(fabl_idl PUBLIC cxx_std_17)
target_include_directories(fabl_idl PUBLIC $<BUILD_INTERFACE:${GEN_DIR}> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(fabl_idl PUBLIC fastrtps fastcdr)
set_target_properties(fabl_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
install(TARGETS fabl_idl EXPORT fabl_idlTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${GEN_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY msg DESTINATION share/${PROJECT_NAME})
# The IDL as any IDL compiler can take it (with include guards), and as ROS 2's translator wrote it.
install(DIRECTORY ${IDL_DIR}/ DESTINATION share/${PROJECT_NAME}/idl)
install(DIRECTORY ${IDL_RAW_DIR}/ DESTINATION share/${PROJECT_NAME}/idl_rosidl)
install(EXPORT fabl_idlTargets NAMESPACE fabl_idl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fabl_idl)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fabl_idlConfig.cmake
  "include(CMakeFindDependencyMacro)\nfind_dependency(fastcdr)\nfind_dependency(fastrtps)\ninclude(\"\${CMAKE_CURRENT_LIST_DIR}/fabl_idlTargets.cmake\")\n"
  "# The messages' IDL (with include guards), for other IDL compilers such as Cyclone DDS's idlc.\n"
  "get_filename_component(fabl_idl_IDL_DIR \"\${CMAKE_CURRENT_LIST_DIR}/../../../share/fabl_idl/idl\" ABSOLUTE)\n"
  "set(fabl_idl_ROS_GID_SIZE ${FABL_ROS_GID_SIZE})\n"
  "include(\"\${CMAKE_CURRENT_LIST_DIR}/fabl_idl_cyclone.cmake\")\n")
include(CMakePackageConfigHelpers)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fabl_idlConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fabl_idlConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/fabl_idlConfigVersion.cmake
  ${CMAKE_CURRENT_SOURCE_DIR}/cmake/fabl_idl_cyclone.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fabl_idl)

option(BUILD_TESTING "Build the tests" ON)
if(BUILD_TESTING)
  include(CTest)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(test_fabl_idl test/test_fabl_idl.cpp)
  target_link_libraries(test_fabl_idl PRIVATE fabl_idl GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_fabl_idl PRIVATE FABL_IDL_RAW_DIR="${IDL_RAW_DIR}")
  gtest_discover_tests(test_fabl_idl DISCOVERY_TIMEOUT 60)
endif()
