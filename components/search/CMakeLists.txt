# The search: planner, vision and search manager components.
lookout_add_component_library(lookout_search_components
  SOURCES conversions.cpp object_catalogue.cpp planner_component.cpp vision_component.cpp search_manager.cpp
  LIBS lookout_planning lookout_planning_octomap lookout_vision lookout_sim_planning
       lookout_sim_world lookout_sim_octomap nlohmann_json::nlohmann_json)
