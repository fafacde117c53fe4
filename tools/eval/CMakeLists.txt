# lookout eval vision (`lookout-eval`): the paper's vision evaluation on the simulator's eval worlds.
if(TARGET lookout_sim_world)
  add_library(lookout_vision_eval STATIC vision_eval.cpp)
  target_link_libraries(lookout_vision_eval PUBLIC lookout_vision lookout_sim_world
                                                   nlohmann_json::nlohmann_json)
  add_executable(lookout-eval eval_main.cpp)
  target_link_libraries(lookout-eval PRIVATE lookout_vision_eval)
  target_compile_definitions(lookout-eval
                             PRIVATE LOOKOUT_WORLDS_DIR="${PROJECT_SOURCE_DIR}/launch_scripts/worlds")
  install(TARGETS lookout-eval RUNTIME DESTINATION bin)
endif()
