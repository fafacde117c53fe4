# Command-line tools. `lookout VERB ...` runs the executable `lookout-VERB` beside it, so every
# tool is built into one folder.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
add_executable(lookout lookout_main.cpp)
foreach(tool topic plan train render octomap vision eval search objects world)
  add_subdirectory(${tool})
endforeach()
