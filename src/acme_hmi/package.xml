<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>acme_hmi</name>
  <version>0.1.0</version>
  <description>Operator panel of ACME: an offline web application (status, job, run, holes, jog, history) served by a client node of the graph.</description>
  <maintainer email="maintainers@acme-cell.example.org">ACME cell maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>acme_msgs</exec_depend>
  <exec_depend>acme_common</exec_depend>
  <exec_depend>acme_kinematics</exec_depend>
  <exec_depend>acme_sequencer</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-uvicorn</exec_depend>
  <exec_depend>python3-websockets</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- Starlette and anyio (pip) have no rosdep key: README.md says to pip install them. -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-selenium</test_depend>
  <test_depend>chromium-browser</test_depend>
  <test_depend>chromedriver</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
