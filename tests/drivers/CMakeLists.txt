# Tests of the simulator's world/rendering library and the lookout-render tool.
lookout_add_gtest(sim_world_test SOURCES world_test.cpp LIBS lookout_sim_world lookout_vision)
lookout_add_gtest(sim_camera_render_test SOURCES camera_render_test.cpp LIBS lookout_sim_world)
lookout_add_gtest(sim_laser_test SOURCES laser_test.cpp LIBS lookout_sim_world)
lookout_add_gtest(sim_laser_map_test SOURCES laser_map_test.cpp LIBS lookout_sim_world)
target_compile_definitions(sim_laser_map_test PRIVATE LOOKOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lookout_add_gtest(sim_base_test SOURCES base_test.cpp LIBS lookout_sim_world)
lookout_add_gtest(sim_ptz_test SOURCES ptz_test.cpp LIBS lookout_sim_world)
# One camera description (common/camera.hpp) behind the simulator's, planner's and vision's.
lookout_add_gtest(sim_camera_description_test SOURCES camera_description_test.cpp
                  LIBS lookout_sim_planning lookout_vision)
target_compile_definitions(sim_camera_description_test
                           PRIVATE LOOKOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# tools/CMakeLists.txt adds tools/render; until it does, build the tool here for its test.
if(NOT TARGET lookout-render)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tools/render ${PROJECT_BINARY_DIR}/tools/render)
endif()
add_test(NAME sim_render_tool_test
         COMMAND ${CMAKE_COMMAND} -DRENDER=$<TARGET_FILE:lookout-render>
                 -DWORLD=${PROJECT_SOURCE_DIR}/launch_scripts/worlds/office_room.yaml
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/render_tool_test.png
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/render_tool_test.cmake)

if(LOOKOUT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(sim_render_benchmark camera_render_benchmark.cpp)
  target_link_libraries(sim_render_benchmark PRIVATE lookout_sim_world benchmark::benchmark)
  target_compile_definitions(sim_render_benchmark
                             PRIVATE LOOKOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(TARGET lookout_sim_planning)
  lookout_add_gtest(sim_planning_map_test SOURCES planning_map_test.cpp LIBS lookout_sim_planning)
endif()

# The simulator's driver components (docs/simulator.md).
if(TARGET lookout_sim_components)
  lookout_add_gtest(sim_robot_test SOURCES simulated_robot_test.cpp LIBS lookout_sim_components)
  target_compile_definitions(sim_robot_test PRIVATE LOOKOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Linked whole so the component's registration runs, as in the container.
  lookout_add_gtest(sim_component_test SOURCES simulator_component_test.cpp
                    LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,lookout_sim_components>")
  target_compile_definitions(sim_component_test PRIVATE LOOKOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME sim_drivers_launch_test
           COMMAND ${CMAKE_COMMAND} -DCONTAINER=$<TARGET_FILE:lookout_container>
                   -DLAUNCH=${PROJECT_SOURCE_DIR}/launch_scripts/sim_drivers.launch.yaml
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sim_drivers_launch_test
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_drivers_launch_test.cmake)
  lookout_dds_test_environment(sim_launch_env)
  set_tests_properties(sim_drivers_launch_test PROPERTIES ENVIRONMENT "${sim_launch_env}")
endif()
if(TARGET lookout_sim_components AND TARGET lookout_container)
  # The simulator in its own process, driven over loopback DDS.
  lookout_add_gtest(sim_dds_test SOURCES simulator_dds_test.cpp LIBS lookout_runtime)
  target_compile_definitions(sim_dds_test PRIVATE LOOKOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  LOOKOUT_CONTAINER="$<TARGET_FILE:lookout_container>")
  add_dependencies(sim_dds_test lookout_container)
endif()
