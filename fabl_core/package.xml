<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fabl_core</name>
  <version>0.1.0</version>
  <description>FABL: simultaneous feature and body-part learning for skeleton-based behaviour recognition (pure C++ library and the fabl command-line tool; no middleware).</description>
  <maintainer email="fabl@example.org">FABL maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <build_depend>libcli11-dev</build_depend>
  <depend>fmt</depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <test_depend>gtest</test_depend>
  <!-- the benchmark programs are part of the default build (FABL_BUILD_BENCHMARKS) -->
  <build_depend>benchmark</build_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
