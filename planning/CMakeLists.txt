# Pure planning library (paper section 2): no DDS, no runtime; Eigen and the standard library.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(lookout_planning STATIC
  map.cpp
  options.cpp
  object_constraints.cpp
  occupancy_grid.cpp
  graph_from_map.cpp
  rooms.cpp
  views.cpp
  set_cover.cpp
  view_plan.cpp
  view_planning.cpp
  grid_planner.cpp
  view_planner.cpp
  exhaustive_planner.cpp
  room_allocation.cpp
  fleet.cpp)
target_include_directories(lookout_planning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lookout_planning PUBLIC Eigen3::Eigen)
target_compile_features(lookout_planning PUBLIC cxx_std_20)

# Exact solver for comparison (libglpk-dev); optional so the library builds without it.
find_path(GLPK_INCLUDE_DIR glpk.h)
find_library(GLPK_LIBRARY glpk)
if(GLPK_INCLUDE_DIR AND GLPK_LIBRARY)
  add_library(lookout_planning_ilp STATIC ilp_cover.cpp)
  target_include_directories(lookout_planning_ilp SYSTEM PUBLIC ${GLPK_INCLUDE_DIR})
  target_link_libraries(lookout_planning_ilp PUBLIC lookout_planning ${GLPK_LIBRARY})
  target_compile_definitions(lookout_planning_ilp PUBLIC LOOKOUT_HAVE_GLPK=1)
else()
  message(STATUS "GLPK not found (apt-get install libglpk-dev): no ILP solver, no --solver ilp")
endif()

# The OctoMap 3D-aware planner (issue 7), behind the same ViewPlanner interface.
find_package(octomap REQUIRED)
add_library(lookout_planning_octomap STATIC octomap_planner.cpp)
target_include_directories(lookout_planning_octomap SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(lookout_planning_octomap PUBLIC lookout_planning ${OCTOMAP_LIBRARIES})

# The navigation graph file (issue 24), read by the YAML layer of common/ the world files use.
add_library(lookout_planning_graph_file STATIC graph_file.cpp)
target_link_libraries(lookout_planning_graph_file PUBLIC lookout_planning lookout_common)
