# The Nav2 bridge component (Nav2Bridge): base/goal and base/state over a ROS 2 Nav2 robot's
# /goal_pose, /amcl_pose and navigate_to_pose status (issue 24), linked whole into lookout_container.
lookout_add_component_library(lookout_nav2_bridge_components
  SOURCES components/nav2_bridge.cpp)
