# Command-line tools, run as a user runs them.
if(TARGET lookout-detect AND TARGET lookout-train)
  add_test(NAME tools_vision_detect_recognize
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vision_tools_test.sh ${PROJECT_BINARY_DIR}/tools
                   ${CMAKE_CURRENT_BINARY_DIR}/vision_tools)
  set_tests_properties(tools_vision_detect_recognize PROPERTIES TIMEOUT 300)
endif()
