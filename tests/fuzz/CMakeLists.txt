# libFuzzer harnesses (LOOKOUT_FUZZ=ON, clang): one executable per parser, run by
# launch_scripts/fuzz.sh over the seed corpora in corpus/<target>/.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
add_library(lookout_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(lookout_fuzz_support PUBLIC ${OpenCV_LIBS})
target_include_directories(lookout_fuzz_support SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

set(LOOKOUT_FUZZ_TARGETS)
function(lookout_add_fuzzer name)
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} PRIVATE lookout_fuzz_support ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(LOOKOUT_FUZZ_TARGETS ${LOOKOUT_FUZZ_TARGETS} fuzz_${name} PARENT_SCOPE)
endfunction()

lookout_add_fuzzer(world lookout_sim_world)
lookout_add_fuzzer(launch lookout_runtime)
lookout_add_fuzzer(vision_options lookout_vision)
lookout_add_fuzzer(objects_file lookout_vision)
lookout_add_fuzzer(object_database lookout_vision)
lookout_add_fuzzer(octomap lookout_planning_octomap)
lookout_add_fuzzer(cdr lookout_idl)
lookout_add_fuzzer(cdr_reader lookout_idl)
# The generated C types and descriptors are lookout_idl's private part: the CDR harness needs them.
target_link_libraries(fuzz_cdr PRIVATE lookout_idl_c)

add_custom_target(fuzzers DEPENDS ${LOOKOUT_FUZZ_TARGETS})
