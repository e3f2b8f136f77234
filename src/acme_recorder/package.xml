<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>acme_recorder</name>
  <version>0.1.0</version>
  <description>Records ACME jobs as rosbag2 directories with MCAP storage (readable by ros2 bag, Foxglove, rosbags), one per job or on demand.</description>
  <maintainer email="maintainers@acme-cell.example.org">ACME cell maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>acme_msgs</exec_depend>
  <exec_depend>acme_common</exec_depend>
  <exec_depend>action_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <!-- mcap (pip) has no rosdep key: README.md says to pip install it. -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
