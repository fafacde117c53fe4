// The camera driver's calibration: a ROS camera_calibration YAML file (what camera_calibration and
// camera_info_manager write) read into the numbers a sensor_msgs/CameraInfo carries, and the
// zoom calibration table (horizontal field of view per zoom step or magnification). Pure: yaml-cpp
// through common/yaml_reader, no OpenCV, no DDS.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "common/camera.hpp"
#include "common/yaml_reader.hpp"

namespace lookout::drivers::camera {

// One camera's calibration, field for field what sensor_msgs/CameraInfo takes (row-major).
struct CameraCalibration {
  int image_width = 0;
  int image_height = 0;
  std::string camera_name;
  std::array<double, 9> K{};                   // camera_matrix, 3x3
  std::string distortion_model = "plumb_bob";  // plumb_bob, rational_polynomial, equidistant
  std::vector<double> D;                       // distortion_coefficients, 1xN
  std::array<double, 9> R{};                   // rectification_matrix, 3x3
  std::array<double, 12> P{};                  // projection_matrix, 3x4

  double fx() const { return K[0]; }
  double fy() const { return K[4]; }
  double cx() const { return K[2]; }
  double cy() const { return K[5]; }

  bool operator==(const CameraCalibration&) const = default;
};

// The number of coefficients a distortion model has (plumb_bob 5, rational_polynomial 8,
// equidistant 4); 0 for a model this driver does not know.
std::size_t distortion_count(const std::string& model);

// Reads a ROS camera_calibration YAML file: image_width, image_height, camera_name,
// camera_matrix, distortion_model, distortion_coefficients, rectification_matrix and
// projection_matrix, every one required, each matrix {rows, cols, data} of 3x3, 1xN (N the
// model's count), 3x3 and 3x4; positive focal lengths in K and P; finite numbers; unknown keys
// and keys given twice refused. Errors are common::YamlError, "FILE:LINE: KEY: message".
CameraCalibration read_calibration(const std::filesystem::path& path);
// The same from text; `file` names it in errors.
CameraCalibration parse_calibration(const std::string& text, const std::string& file);

// The file camera_calibration writes for `c` (numbers in shortest round-trip form: reading it
// back gives `c` exactly).
std::string calibration_yaml(const CameraCalibration& c);
// Writes calibration_yaml(c) to `path`; throws std::runtime_error when it cannot.
void write_calibration(const CameraCalibration& c, const std::filesystem::path& path);

// A calibration with K of an ideal pinhole `width` x `height` whose horizontal field of view is
// `hfov_deg`, no distortion (plumb_bob, zeros), R identity and P = [K | 0].
CameraCalibration ideal_calibration(int width, int height, double hfov_deg,
                                    const std::string& camera_name = "camera");

// Horizontal field of view at 1x from K's fx and the image width, degrees.
double horizontal_fov_deg(const CameraCalibration& c);

// The camera as the search describes it: image size and field of view at 1x from `c`, the rest
// (zoom range, head limits, mount) from `base`.
CameraDescription camera_description(const CameraCalibration& c,
                                     const CameraDescription& base = kPaperCamera);

// The zoom calibration: horizontal field of view (degrees) at measured zoom positions (a head's
// zoom steps, or magnifications), interpolated between them.
class ZoomTable {
 public:
  struct Point {
    double zoom;      // zoom step or magnification, strictly increasing along the table
    double hfov_deg;  // in (0, 180), strictly decreasing along the table
    bool operator==(const Point&) const = default;
  };

  // Throws std::invalid_argument unless there are at least two points, all finite, zooms strictly
  // increasing and fields of view in (0, 180) strictly decreasing; the message names the point.
  explicit ZoomTable(std::vector<Point> points);

  // Reads `[[zoom, hfov_deg], ...]` at `node` (`key` names it in errors, as the reader's other
  // errors do): every check of the constructor, as "FILE:LINE: KEY[i]: message".
  static ZoomTable from_yaml(const YAML::Node& node, const common::YamlReader& reader,
                             const std::string& key);

  // Horizontal field of view at `zoom`, degrees, clamped to the table's ends. Between two points
  // the focal length (1 / tan(hfov / 2)) is interpolated linearly in the zoom: exact for an ideal
  // lens whose zoom is its magnification.
  double hfov_deg(double zoom) const;
  // The zoom whose field of view is `hfov_deg`, clamped to the table's ends (the inverse of
  // hfov_deg).
  double zoom_for_hfov(double hfov_deg) const;

  double zoom_min() const { return points_.front().zoom; }
  double zoom_max() const { return points_.back().zoom; }
  const std::vector<Point>& points() const { return points_; }

 private:
  std::vector<Point> points_;
};

// The calibration `c`, measured at zoom `calibration_zoom`, at zoom `zoom`: K's and P's focal
// lengths (and P's Tx, Ty, which scale with them) multiplied by how much the focal length grows
// from one zoom to the other, from the zoom table's fields of view, or as an ideal lens's
// magnification (zoom / calibration_zoom) without one (`table` null). The principal point, the
// distortion and R stay: a zoom lens calibrated at one zoom is described at another only that far.
// Throws std::invalid_argument unless both zooms are positive and finite.
CameraCalibration calibration_at_zoom(const CameraCalibration& c, double calibration_zoom,
                                      double zoom, const ZoomTable* table);

}  // namespace lookout::drivers::camera
