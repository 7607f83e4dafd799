<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fabl_workspace_tests</name>
  <version>0.1.0</version>
  <description>Workspace-level tests: the installed fabl tool end to end on recordings the tests write themselves.</description>
  <maintainer email="fabl@example.org">FABL maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>
  <depend>fabl_core</depend>
  <!-- the demo tests run the node, the replay tool and the bridge; the consumer test builds against them -->
  <test_depend>fabl_idl</test_depend>
  <test_depend>fabl_dds_node</test_depend>
  <test_depend>fabl_baxter_bridge</test_depend>
  <test_depend>nlohmann-json-dev</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>cmake</test_depend>
  <test_depend>qemu-user</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
