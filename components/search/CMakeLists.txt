# The search: planner, vision and search manager components. They learn the world as a robot
# does (topics, map and objects files) and link no simulator library.
lookout_add_component_library(lookout_search_components
  SOURCES conversions.cpp object_catalogue.cpp planner.cpp vision.cpp search_manager.cpp search_report.cpp
          scan_localizer.cpp
  LIBS lookout_planning lookout_planning_octomap lookout_planning_graph_file lookout_localization
       lookout_vision lookout_common
       nlohmann_json::nlohmann_json)
