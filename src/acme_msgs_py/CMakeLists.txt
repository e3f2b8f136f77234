cmake_minimum_required(VERSION 3.8)
project(acme_msgs_py)

find_package(ament_cmake REQUIRED)
find_package(ament_cmake_python REQUIRED)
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
  "srv/BatchInverseKinematics.srv"
  "srv/ForwardKinematics.srv"
  "srv/InjectFault.srv"
  "srv/InverseKinematics.srv"
  "action/Drill.action"
  "action/DrillSequence.action"
  "action/MoveTo.action"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs sensor_msgs
)

# The Python helpers (joint names, conversions) install beside the generated msg/srv/action
# modules; rosidl_generator_py already installs the package itself and its __init__.py.
install(DIRECTORY ${PROJECT_NAME}/ DESTINATION ${PYTHON_INSTALL_DIR}/${PROJECT_NAME}
  FILES_MATCHING PATTERN "*.py")

# The repository's config/ (one YAML per concern) ships with the interfaces, so that installed
# programs find their defaults: see acme_msgs_py.config_files.
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../../config/ DESTINATION share/${PROJECT_NAME}/config
  FILES_MATCHING PATTERN "*.yaml")

ament_export_dependencies(rosidl_default_runtime)
ament_package()
