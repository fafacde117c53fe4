# Unit tests per library, integration tests over loopback DDS, benchmarks.
foreach(dir common runtime integration planning localization vision camera_driver nav2_bridge ptz_visca drivers sim components fleet tools eval dashboard bench)
  add_subdirectory(${dir})
endforeach()
