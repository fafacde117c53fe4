# The simulator's pure world/rendering library: world files, the rendered PTZ camera, the laser,
# the base and the PTZ motion model. No DDS here; the driver components wrap it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

add_library(lookout_sim_world
  options.cpp
  texture.cpp
  geometry.cpp
  world.cpp
  camera.cpp
  laser.cpp
  laser_map.cpp
  base.cpp
  reservations.cpp
  ptz.cpp
  ground_truth.cpp)
target_include_directories(lookout_sim_world PUBLIC ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lookout_sim_world PUBLIC ${OpenCV_LIBS} Eigen3::Eigen lookout_common
                                        lookout_planning_graph_file)
# The renderer's inner loops dominate a search's run time: optimise even in debug-ish builds.
target_compile_options(lookout_sim_world PRIVATE $<$<CONFIG:RelWithDebInfo>:-O3>)

# Generated worlds and their objects files (issue 23; docs/world_format.md, Generated worlds).
add_library(lookout_sim_generator world_generator.cpp)
target_link_libraries(lookout_sim_generator PUBLIC lookout_sim_world PRIVATE lookout_vision yaml-cpp)

# The world as the planner's input types, when the planning library is part of the build.
if(TARGET lookout_planning)
  add_library(lookout_sim_planning planning_map.cpp)
  target_link_libraries(lookout_sim_planning PUBLIC lookout_sim_world lookout_planning)
endif()

# A 3D OctoMap of a world by simulated depth sweeps from the nodes (issue 7).
find_package(octomap REQUIRED)
add_library(lookout_sim_octomap STATIC octomap_builder.cpp)
target_include_directories(lookout_sim_octomap SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(lookout_sim_octomap PUBLIC lookout_sim_world ${OCTOMAP_LIBRARIES})

# The driver components (camera, PTZ, laser, base, map, OctoMap) over the runtime;
# docs/simulator.md.
lookout_add_component_library(lookout_sim_components
  SOURCES components/simulated_robot.cpp components/messages.cpp components/simulator.cpp
  LIBS lookout_sim_world lookout_sim_octomap lookout_planning_octomap)
