# Shared by the three packages here: generate every msg/srv/action file of the calling package.
# Usage (after project()): set(UPSTREAM_DEPENDENCIES ...) then include(../upstream_interfaces.cmake).
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
foreach(dependency IN LISTS UPSTREAM_DEPENDENCIES)
  find_package(${dependency} REQUIRED)
endforeach()
file(GLOB interface_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg ${CMAKE_CURRENT_SOURCE_DIR}/srv/*.srv ${CMAKE_CURRENT_SOURCE_DIR}/action/*.action)
list(SORT interface_files)
rosidl_generate_interfaces(${PROJECT_NAME} ${interface_files} DEPENDENCIES ${UPSTREAM_DEPENDENCIES})
ament_export_dependencies(rosidl_default_runtime)
ament_package()
