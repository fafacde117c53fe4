# Message types. The .idl files are the single source of truth: idlc generates the C types and
# topic descriptors for the wire, idl/generate_cpp.py the C++ structs and their type support.
# Nothing generated is committed.
set(LOOKOUT_IDL_FILES
    ${CMAKE_CURRENT_SOURCE_DIR}/builtin_interfaces.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/std_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/geometry_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/sensor_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/nav_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/octomap_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/unique_identifier_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/action_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/lookout_msgs.idl)

idlc_generate(TARGET lookout_idl_c FILES ${LOOKOUT_IDL_FILES} INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}
              DEFAULT_EXTENSIBILITY final)

set(cpp_outputs ${CMAKE_CURRENT_BINARY_DIR}/msg/all_types.hpp)
foreach(idl ${LOOKOUT_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  list(APPEND cpp_outputs ${CMAKE_CURRENT_BINARY_DIR}/msg/${stem}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${cpp_outputs}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/generate_cpp.py
          ${CMAKE_CURRENT_BINARY_DIR}/msg ${LOOKOUT_IDL_FILES}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/generate_cpp.py ${LOOKOUT_IDL_FILES}
  COMMENT "Generating C++ message types")
add_custom_target(lookout_idl_cpp_generate DEPENDS ${cpp_outputs})

add_library(lookout_idl STATIC validation.cpp type_registry.cpp names.cpp plan_mirror.cpp)
# The generated C sources become part of this library only (not of its users).
target_link_libraries(lookout_idl PRIVATE lookout_idl_c)
target_link_libraries(lookout_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(lookout_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(lookout_idl lookout_idl_cpp_generate lookout_idl_c_generate)
