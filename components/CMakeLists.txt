# The component runtime, the container, and the components.
add_library(lookout_runtime STATIC
  runtime/context.cpp
  runtime/executor.cpp
  runtime/launch.cpp
  runtime/logging.cpp
  runtime/names.cpp
  runtime/node.cpp
  runtime/parameters.cpp
  runtime/qos.cpp
  runtime/registry.cpp
  runtime/serdata.cpp
  runtime/timer.cpp)
target_link_libraries(lookout_runtime PUBLIC lookout_idl lookout_common CycloneDDS::ddsc
                                             spdlog::spdlog yaml-cpp Threads::Threads)

add_executable(lookout_container container_main.cpp)
target_link_libraries(lookout_container PRIVATE lookout_runtime)
# A container runs for hours and frees frames, SIFT pyramids and maps as often as it makes them.
# With glibc's allocator its resident memory kept growing from that fragmentation (soak test: +7%
# to +12% over 18 searches while the live heap grew 0.3 MB); with jemalloc it stays flat at the
# same speed (docs/RELIABILITY.md). Linked into the container, jemalloc serves every library in
# it (OpenCV, Cyclone DDS). The sanitizers bring their own allocator, so those builds keep glibc's.
if(NOT LOOKOUT_SANITIZE AND NOT LOOKOUT_FUZZ)
  find_library(LOOKOUT_JEMALLOC NAMES jemalloc REQUIRED)
  target_link_libraries(lookout_container PRIVATE
    "-Wl,--push-state,--no-as-needed" ${LOOKOUT_JEMALLOC} "-Wl,--pop-state")
endif()

# lookout_add_component_library(NAME SOURCES... [LIBS ...]): a library of components that
# register themselves; it is linked whole into the container (and into tests that ask).
function(lookout_add_component_library name)
  cmake_parse_arguments(C "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${name} STATIC ${C_SOURCES})
  target_link_libraries(${name} PUBLIC lookout_runtime ${C_LIBS})
  target_link_libraries(lookout_container PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${name}>")
endfunction()

lookout_add_component_library(lookout_demo_components
  SOURCES demo/synthetic_camera.cpp demo/frame_rate_monitor.cpp)

# Several robots, one search (issue 27, docs/FLEET.md): one coordinator per robot. It takes the
# graph and plan conversions of the search components, so it links them as the container does.
lookout_add_component_library(lookout_fleet_components
  SOURCES fleet/coordinator.cpp fleet/fleet_messages.cpp
  LIBS lookout_planning "$<LINK_LIBRARY:WHOLE_ARCHIVE,lookout_search_components>")
