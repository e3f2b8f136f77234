cmake_minimum_required(VERSION 3.8)
project(acme_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(sensor_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/AvcTelemetry.msg"
  "msg/CellHandshake.msg"
  "msg/ClampForce.msg"
  "msg/Hole.msg"
  "msg/HoleResult.msg"
  "msg/MachineState.msg"
  "msg/Reachability.msg"
  "msg/ToolState.msg"
  "msg/VacuumState.msg"
  "msg/CobotGrip.msg"
  "srv/BatchInverseKinematics.srv"
  "srv/ForwardKinematics.srv"
  "srv/InjectFault.srv"
  "srv/InverseKinematics.srv"
  "action/Drill.action"
  "action/DrillSequence.action"
  "action/MoveTo.action"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs sensor_msgs
)


ament_export_dependencies(rosidl_default_runtime)
ament_package()
