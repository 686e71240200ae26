cmake_minimum_required(VERSION 3.8)
project(ccav_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(nav_msgs REQUIRED)
find_package(action_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/RateReport.msg"
  "msg/RateReportArray.msg"
  "msg/SegmentCoverage.msg"
  "msg/CoreNode.msg"
  "msg/GammaCell.msg"
  "msg/GammaCellMap.msg"
  "msg/EffectiveSpeedMap.msg"
  "msg/CctcParameters.msg"
  "msg/CellControl.msg"
  "msg/ChannelAllocation.msg"
  "msg/AvState.msg"
  "msg/TripResult.msg"
  "msg/Scenario.msg"
  "msg/SimClock.msg"
  "msg/UncoveredStretch.msg"
  "msg/RouteRequests.msg"
  "msg/RouteResponses.msg"
  "srv/GetRoute.srv"
  "srv/GetRoutes.srv"
  "action/TrackRoute.action"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs nav_msgs action_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
