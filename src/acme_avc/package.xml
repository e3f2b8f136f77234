<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>acme_avc</name>
  <version>0.1.0</version>
  <description>Structural dynamics model of ACME and the active vibration control node (voice coil damper).</description>
  <maintainer email="maintainers@acme-cell.example.org">ACME cell maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>acme_msgs</exec_depend>
  <exec_depend>acme_common</exec_depend>
  <exec_depend>acme_kinematics</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-cffi</exec_depend>
  <exec_depend>acme_description</exec_depend>
  <!-- python-control (pip: control) has no rosdep key: README.md says to pip install it. -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
