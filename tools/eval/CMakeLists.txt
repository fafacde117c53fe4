# lookout eval vision (`lookout-eval`): the paper's vision evaluation on the simulator's eval worlds;
# lookout eval search: the report on whole searches of generated worlds (eval_search.sh).
if(TARGET lookout_sim_world AND TARGET lookout_plan_coverage)
  add_library(lookout_vision_eval STATIC vision_eval.cpp)
  target_link_libraries(lookout_vision_eval PUBLIC lookout_vision lookout_sim_world
                                                   nlohmann_json::nlohmann_json)
  # Misses are classified in the world's true geometry (tools/octomap/coverage.hpp).
  add_library(lookout_search_eval STATIC search_eval.cpp search_misses.cpp)
  target_link_libraries(lookout_search_eval PUBLIC lookout_plan_coverage
                                                   nlohmann_json::nlohmann_json)
  add_executable(lookout-eval eval_main.cpp)
  target_link_libraries(lookout-eval PRIVATE lookout_vision_eval lookout_search_eval)
  target_compile_definitions(lookout-eval
                             PRIVATE LOOKOUT_WORLDS_DIR="${PROJECT_SOURCE_DIR}/launch_scripts/worlds")
  install(TARGETS lookout-eval RUNTIME DESTINATION bin)
endif()
