<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>acme_kinematics</name>
  <version>0.1.0</version>
  <description>Forward and inverse pose kinematics of ACME (modified DH + CoreXY), as a library and as ROS services.</description>
  <maintainer email="maintainers@acme-cell.example.org">ACME cell maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>acme_msgs</exec_depend>
  <exec_depend>acme_common</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
