# Unit tests of the VISCA protocol library (drivers/ptz_visca).
lookout_add_gtests(ptz_visca LIBS lookout_ptz_visca EXCEPT transport_test.cpp visca_head_test.cpp
                                                visca_head_container_test.cpp)

# A VISCA camera emulator (pty and UDP loopback), the transports against it, and the ViscaHead
# component against it on both transports.
add_library(lookout_visca_emulator STATIC visca_emulator.cpp)
target_link_libraries(lookout_visca_emulator PUBLIC lookout_ptz_visca Threads::Threads)
add_executable(visca_emulator visca_emulator_main.cpp)
target_link_libraries(visca_emulator PRIVATE lookout_visca_emulator)
lookout_add_gtest(ptz_visca_transport_test SOURCES transport_test.cpp
                  LIBS lookout_ptz_visca_transport lookout_visca_emulator)
# Linked whole so the component's registration runs, as in the container.
lookout_add_gtest(ptz_visca_head_test SOURCES visca_head_test.cpp
                  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,lookout_ptz_visca_components>"
                       lookout_visca_emulator)
# The component in lookout_container, over loopback DDS between processes.
if(TARGET lookout_container)
  lookout_add_gtest(ptz_visca_head_container_test SOURCES visca_head_container_test.cpp
                    LIBS lookout_runtime lookout_visca_emulator)
  target_compile_definitions(ptz_visca_head_container_test
                             PRIVATE LOOKOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                     LOOKOUT_CONTAINER="$<TARGET_FILE:lookout_container>")
  add_dependencies(ptz_visca_head_container_test lookout_container)
endif()
