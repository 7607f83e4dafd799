<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fabl_dds_node</name>
  <version>0.1.0</version>
  <description>Fast DDS participant recognising the behaviour of every tracked person from a skeleton stream, wire-compatible with ROS 2; and fabl_replay, which publishes recordings.</description>
  <maintainer email="fabl@example.org">FABL maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>
  <depend>fabl_core</depend>
  <depend>fabl_idl</depend>
  <depend>fastrtps</depend>
  <depend>yaml-cpp</depend>
  <build_depend>libcli11-dev</build_depend>
  <depend>sqlite3</depend>
  <depend>zstd</depend>
  <depend>lz4</depend>
  <depend>zlib</depend>
  <test_depend>gtest</test_depend>
  <test_depend>cyclonedds-dev</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
