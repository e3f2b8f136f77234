cmake_minimum_required(VERSION 3.8)
project(ur_dashboard_msgs)
set(UPSTREAM_DEPENDENCIES action_msgs builtin_interfaces)
include(${CMAKE_CURRENT_SOURCE_DIR}/../upstream_interfaces.cmake)
