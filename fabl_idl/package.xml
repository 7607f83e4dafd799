<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fabl_idl</name>
  <version>0.1.0</version>
  <description>Messages of the FABL behaviour recogniser (skeletons in, behaviours and statistics out) as ROS 2 interface files; built here into Fast DDS types with ROS 2's type names.</description>
  <maintainer email="fabl@example.org">FABL maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>

  <build_depend>fastddsgen</build_depend>
  <build_depend>rosidl-tools</build_depend>
  <depend>fastcdr</depend>
  <depend>fastrtps</depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
