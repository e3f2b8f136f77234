cmake_minimum_required(VERSION 3.8)
project(ur_msgs)
set(UPSTREAM_DEPENDENCIES builtin_interfaces geometry_msgs)
include(${CMAKE_CURRENT_SOURCE_DIR}/../upstream_interfaces.cmake)
