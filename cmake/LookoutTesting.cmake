# Test helpers: every test that may touch DDS gets its own domain id and the project's
# loopback-only Cyclone DDS configuration, so tests run in parallel and never leave the machine.
find_package(GTest REQUIRED)
include(GoogleTest)

set(LOOKOUT_LOOPBACK_CONFIG ${PROJECT_SOURCE_DIR}/config/cyclonedds_loopback.xml)
set_property(GLOBAL PROPERTY LOOKOUT_NEXT_DOMAIN_ID 100)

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
