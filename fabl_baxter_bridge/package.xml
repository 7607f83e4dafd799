<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fabl_baxter_bridge</name>
  <version>0.1.0</version>
  <description>Turns recognised behaviours into Baxter robot commands (the paper's serving-drinks task): task files, the trigger state machine, joint-space motions within Baxter's limits.</description>
  <maintainer email="fabl@example.org">FABL maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>
  <depend>fabl_core</depend>
  <depend>fabl_idl</depend>
  <depend>fabl_dds_node</depend>
  <depend>yaml-cpp</depend>
  <build_depend>libcli11-dev</build_depend>
  <test_depend>gtest</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
