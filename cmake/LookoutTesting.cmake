# Test helpers: every test that may touch DDS gets its own domain id and the project's
# loopback-only Cyclone DDS configuration, so tests run in parallel and never leave the machine.
find_package(GTest REQUIRED)
include(GoogleTest)

set(LOOKOUT_LOOPBACK_CONFIG ${PROJECT_SOURCE_DIR}/config/cyclonedds_loopback.xml)
# Tests take 20..230; 0..19 stay free for searches and evaluations run by hand beside CTest.
set_property(GLOBAL PROPERTY LOOKOUT_NEXT_DOMAIN_ID 20)

# Returns a domain id no other test uses (Cyclone allows 0..230).
function(lookout_allocate_domain_id out_var)
  get_property(id GLOBAL PROPERTY LOOKOUT_NEXT_DOMAIN_ID)
  math(EXPR next "${id} + 1")
  if(next GREATER 230)
    message(FATAL_ERROR "Out of DDS domain ids for tests")
  endif()
  set_property(GLOBAL PROPERTY LOOKOUT_NEXT_DOMAIN_ID ${next})
  set(${out_var} ${id} PARENT_SCOPE)
endfunction()

# The environment that isolates a test on its own loopback-only DDS domain.
function(lookout_dds_test_environment out_var)
  lookout_allocate_domain_id(domain)
  set(${out_var}
      "LOOKOUT_DOMAIN_ID=${domain};CYCLONEDDS_URI=file://${LOOKOUT_LOOPBACK_CONFIG};LOOKOUT_SOURCE_DIR=${PROJECT_SOURCE_DIR};LOOKOUT_BINARY_DIR=${PROJECT_BINARY_DIR}"
      PARENT_SCOPE)
endfunction()

# lookout_add_gtest(NAME SOURCES... LIBS ... [TIMEOUT s])
# One executable, registered with CTest as a whole (one process, one DDS domain).
function(lookout_add_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  lookout_dds_test_environment(env)
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${env}" TIMEOUT ${T_TIMEOUT}
                                          LABELS "${T_LABELS}")
endfunction()

# lookout_add_cli_test(NAME COMMAND cmd args... [OUTPUT regex] [FAILS] [TIMEOUT s] [LABELS ...])
# A command-line tool run: passes when the output (stdout and stderr) matches OUTPUT and the tool
# exited 0, or with FAILS, exited with an error code (1..125, not a crash by signal). CTest's own
# PASS_REGULAR_EXPRESSION ignores the exit code and WILL_FAIL accepts a crash, so neither alone
# says the tool behaved. Put OUTPUT last: an unbalanced ] in it would swallow the keywords after.
function(lookout_add_cli_test name)
  cmake_parse_arguments(T "FAILS" "OUTPUT;TIMEOUT" "COMMAND;LABELS" ${ARGN})
  list(POP_FRONT T_COMMAND program)
  if(TARGET ${program})
    set(program $<TARGET_FILE:${program}>)
  endif()
  if(T_FAILS)
    set(exit_code "([1-9]|[1-9][0-9]|1[01][0-9]|12[0-5])")
  else()
    set(exit_code "0")
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND sh -c "\"$0\" \"$@\" 2>&1; echo \"[exit code $?]\"" ${program}
                                      ${T_COMMAND})
  lookout_dds_test_environment(env)
  set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${T_OUTPUT}.*\\[exit code ${exit_code}\\]"
                                          ENVIRONMENT "${env}" TIMEOUT ${T_TIMEOUT}
                                          LABELS "${T_LABELS}")
endfunction()

# lookout_add_gtests(PREFIX LIBS ... [EXCEPT file.cpp ...]): every *_test.cpp of the calling
# folder as one test, PREFIX_<stem> (planning_rooms_test), so a new test file needs no CMake edit.
# EXCEPT names the files registered by hand (other libraries, definitions, timeouts).
function(lookout_add_gtests prefix)
  cmake_parse_arguments(T "" "" "LIBS;EXCEPT;LABELS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
       ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  foreach(source ${sources})
    if(source IN_LIST T_EXCEPT)
      continue()
    endif()
    get_filename_component(stem ${source} NAME_WE)
    lookout_add_gtest(${prefix}_${stem} SOURCES ${source} LIBS ${T_LIBS} LABELS "${T_LABELS}")
  endforeach()
endfunction()
