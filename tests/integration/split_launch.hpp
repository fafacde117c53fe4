// A split launch for integration tests: the synthetic camera in process "drivers", the frame
// monitor in "consumers", so every frame the monitor counts came over DDS.
#pragma once

#include <filesystem>
#include <string>

#include "tests/integration/child_process.hpp"

namespace lookout::testing {

inline std::filesystem::path write_split_launch(const std::filesystem::path& dir,
                                                double camera_rate) {
  write_file(dir / "split.launch.yaml", R"(components:
  - name: camera
    class: lookout::demo::SyntheticCamera
    process: drivers
    parameters: {rate: )" + std::to_string(camera_rate) +
                                            R"(}
    remappings: {image_raw: /camera/image_raw}
  - name: monitor
    class: lookout::demo::FrameRateMonitor
    process: consumers
    parameters: {report_period: 0.5}
    remappings: {image: /camera/image_raw}
)");
  return dir / "split.launch.yaml";
}

}  // namespace lookout::testing
