# Unit tests per library, integration tests over loopback DDS, benchmarks.
foreach(dir runtime integration planning vision drivers components tools dashboard bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
