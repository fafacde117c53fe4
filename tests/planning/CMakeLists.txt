# Unit tests of the planning library (behaviour, never wall time) and its benchmark.
lookout_add_gtest(planning_map_test SOURCES map_test.cpp LIBS lookout_planning)
lookout_add_gtest(planning_options_test SOURCES options_test.cpp LIBS lookout_planning)
lookout_add_gtest(planning_object_constraints_test SOURCES object_constraints_test.cpp
                  LIBS lookout_planning)
lookout_add_gtest(planning_occupancy_grid_test SOURCES occupancy_grid_test.cpp LIBS lookout_planning)
lookout_add_gtest(planning_rooms_test SOURCES rooms_test.cpp LIBS lookout_planning)
lookout_add_gtest(planning_views_test SOURCES views_test.cpp LIBS lookout_planning)
lookout_add_gtest(planning_set_cover_test SOURCES set_cover_test.cpp LIBS lookout_planning)
lookout_add_gtest(planning_grid_planner_test SOURCES grid_planner_test.cpp LIBS lookout_planning)
lookout_add_gtest(planning_view_plan_test SOURCES view_plan_test.cpp LIBS lookout_planning)
if(TARGET lookout_planning_ilp)
  lookout_add_gtest(planning_ilp_cover_test SOURCES ilp_cover_test.cpp LIBS lookout_planning_ilp)
endif()
