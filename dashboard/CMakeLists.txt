# The remote dashboard: lookout_dashboard watches a search over DDS and serves a live page.
# lookout_dashboard_core is the part tests use without DDS or a network: state and JSON, tokens,
# images, and the HTTP server.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# Debian's civetweb CMake package names a server binary it does not ship: find the library.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIBRARY civetweb REQUIRED)

set(page_sources ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/web/app.js
                 ${CMAKE_CURRENT_SOURCE_DIR}/web/style.css)
set(page_cpp ${CMAKE_CURRENT_BINARY_DIR}/dashboard_page.cpp)
add_custom_command(
  OUTPUT ${page_cpp}
  COMMAND ${CMAKE_COMMAND} -DWEB_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web -DOUTPUT=${page_cpp} -P
          ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS ${page_sources} ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  COMMENT "Embedding the dashboard page")

add_library(lookout_dashboard_core STATIC auth.cpp dashboard_state.cpp images.cpp server.cpp
                                          ${page_cpp})
target_include_directories(lookout_dashboard_core SYSTEM PUBLIC ${CIVETWEB_INCLUDE_DIR})
target_link_libraries(lookout_dashboard_core PUBLIC lookout_idl nlohmann_json::nlohmann_json
                      spdlog::spdlog ${OpenCV_LIBS} ${CIVETWEB_LIBRARY} Threads::Threads)

add_executable(lookout_dashboard dashboard_main.cpp)
target_link_libraries(lookout_dashboard PRIVATE lookout_dashboard_core lookout_runtime)
