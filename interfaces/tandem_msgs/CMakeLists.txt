# A ROS 2 (ament) package of Tandem's own messages: copy this folder into a ROS 2 workspace's
# src/ and `colcon build`. Not part of Tandem's own build (which uses ../idl/ with idlc).
cmake_minimum_required(VERSION 3.8)
project(tandem_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  msg/SkeletonFused.msg msg/BodyCapsules.msg msg/SafetyStatus.msg msg/IntentionDecision.msg
  msg/TaskEvent.msg msg/ScheduleEntry.msg msg/Schedule.msg msg/SimTick.msg
  msg/CellReport.msg msg/SchedulerAnswer.msg
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs)
ament_package()
