#include "drivers/camera/calibration.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace lookout::drivers::camera {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string shortest(double v) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  if (ec != std::errc()) throw std::runtime_error("cannot format a number");
  return std::string(buffer, end);
}

std::string list(const double* data, std::size_t n) {
  std::string out = "[";
  for (std::size_t i = 0; i < n; ++i) out += (i ? ", " : "") + shortest(data[i]);
  return out + "]";
}

std::string shape(int rows, int cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

// `root[key]`: {rows, cols, data} of a rows x cols matrix, row-major.
std::vector<double> read_matrix(const common::YamlReader& reader, const YAML::Node& root,
                                const char* key, int rows, int cols, const std::string& why = "") {
  const std::string path = key;
  const YAML::Node node = reader.require(root, key, "");
  reader.allow_keys(node, path, {"rows", "cols", "data"});
  const std::string wanted =
      " (" + (why.empty() ? "a " + shape(rows, cols) + " matrix" : why) + ")";
  const YAML::Node rows_node = reader.require(node, "rows", path);
  if (const int r = reader.integer(rows_node, path + ".rows"); r != rows) {
    reader.fail(rows_node, path + ".rows",
                "must be " + std::to_string(rows) + wanted + ", got " + std::to_string(r));
  }
  const YAML::Node cols_node = reader.require(node, "cols", path);
  if (const int c = reader.integer(cols_node, path + ".cols"); c != cols) {
    reader.fail(cols_node, path + ".cols",
                "must be " + std::to_string(cols) + wanted + ", got " + std::to_string(c));
  }
  const YAML::Node data = reader.require(node, "data", path);
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  if (!data.IsSequence() || data.size() != n) {
    reader.fail(data, path + ".data",
                "must be a list of " + std::to_string(n) + " numbers (" + shape(rows, cols) +
                    ", row-major), got " +
                    (data.IsSequence() ? std::to_string(data.size()) : std::string("no list")));
  }
  std::vector<double> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(reader.number(data[i], path + ".data[" + std::to_string(i) + "]"));
  }
  return out;
}

void require_positive_focal(const common::YamlReader& reader, const YAML::Node& root,
                            const char* key, const std::vector<double>& m, std::size_t fx_index,
                            std::size_t fy_index) {
  const YAML::Node data = root[key]["data"];
  for (const auto& [index, name] : {std::pair{fx_index, "fx"}, std::pair{fy_index, "fy"}}) {
    if (!(m[index] > 0)) {
      reader.fail(
          data[index], std::string(key) + ".data[" + std::to_string(index) + "]",
          std::string("the focal length ") + name + " must be positive, got " + shortest(m[index]));
    }
  }
}

int positive_int(const common::YamlReader& reader, const YAML::Node& root, const char* key) {
  const YAML::Node n = reader.require(root, key, "");
  const int v = reader.integer(n, key);
  if (v <= 0) reader.fail(n, key, "must be a positive number of pixels, got " + n.Scalar());
  return v;
}

template <std::size_t N>
std::array<double, N> to_array(const std::vector<double>& v) {
  std::array<double, N> a{};
  std::copy_n(v.begin(), N, a.begin());
  return a;
}

}  // namespace

std::size_t distortion_count(const std::string& model) {
  if (model == "plumb_bob") return 5;
  if (model == "rational_polynomial") return 8;
  if (model == "equidistant") return 4;
  return 0;
}

CameraCalibration parse_calibration(const std::string& text, const std::string& file) {
  const common::YamlReader reader(file);
  const YAML::Node root = common::YamlReader::parse(text, reader);
  reader.allow_keys(
      root, "",
      {"image_width", "image_height", "camera_name", "camera_matrix", "distortion_model",
       "distortion_coefficients", "rectification_matrix", "projection_matrix"});
  CameraCalibration c;
  c.image_width = positive_int(reader, root, "image_width");
  c.image_height = positive_int(reader, root, "image_height");
  c.camera_name = reader.text(reader.require(root, "camera_name", ""), "camera_name");

  const auto K = read_matrix(reader, root, "camera_matrix", 3, 3);
  require_positive_focal(reader, root, "camera_matrix", K, 0, 4);
  if (K[6] != 0 || K[7] != 0 || K[8] != 1) {
    reader.fail(root["camera_matrix"]["data"], "camera_matrix.data",
                "the last row must be [0, 0, 1], got " + list(K.data() + 6, 3));
  }
  c.K = to_array<9>(K);

  const YAML::Node model = reader.require(root, "distortion_model", "");
  c.distortion_model = reader.text(model, "distortion_model");
  const std::size_t count = distortion_count(c.distortion_model);
  if (count == 0) {
    reader.fail(model, "distortion_model",
                "unknown model '" + c.distortion_model +
                    "' (known: plumb_bob, rational_polynomial, equidistant)");
  }
  c.D = read_matrix(reader, root, "distortion_coefficients", 1, static_cast<int>(count),
                    std::to_string(count) + " coefficients for " + c.distortion_model);

  c.R = to_array<9>(read_matrix(reader, root, "rectification_matrix", 3, 3));
  const auto P = read_matrix(reader, root, "projection_matrix", 3, 4);
  require_positive_focal(reader, root, "projection_matrix", P, 0, 5);
  c.P = to_array<12>(P);
  return c;
}

CameraCalibration read_calibration(const std::filesystem::path& path) {
  const common::YamlReader reader(path.string());
  std::ifstream in(path);
  if (!in) reader.fail(YAML::Node(), "(file)", "cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_calibration(buffer.str(), path.string());
}

std::string calibration_yaml(const CameraCalibration& c) {
  YAML::Emitter name;
  name << c.camera_name;
  std::ostringstream out;
  const auto matrix = [&](const char* key, int rows, int cols, const double* data) {
    out << key << ":\n  rows: " << rows << "\n  cols: " << cols << "\n  data: "
        << list(data, static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) << "\n";
  };
  out << "image_width: " << c.image_width << "\n"
      << "image_height: " << c.image_height << "\n"
      << "camera_name: " << name.c_str() << "\n";
  matrix("camera_matrix", 3, 3, c.K.data());
  out << "distortion_model: " << c.distortion_model << "\n";
  matrix("distortion_coefficients", 1, static_cast<int>(c.D.size()), c.D.data());
  matrix("rectification_matrix", 3, 3, c.R.data());
  matrix("projection_matrix", 3, 4, c.P.data());
  return out.str();
}

void write_calibration(const CameraCalibration& c, const std::filesystem::path& path) {
  std::ofstream out(path);
  out << calibration_yaml(c);
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write the calibration file");
}

CameraCalibration ideal_calibration(int width, int height, double hfov_deg,
                                    const std::string& camera_name) {
  CameraCalibration c;
  c.image_width = width;
  c.image_height = height;
  c.camera_name = camera_name;
  const double f = pinhole::focal_length_px(width, hfov_deg * kDeg);
  const double cx = width / 2.0;
  const double cy = height / 2.0;
  c.K = {f, 0, cx, 0, f, cy, 0, 0, 1};
  c.distortion_model = "plumb_bob";
  c.D.assign(5, 0.0);
  c.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.P = {f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0};
  return c;
}

double horizontal_fov_deg(const CameraCalibration& c) {
  return pinhole::fov_of(c.image_width, c.fx()) / kDeg;
}

CameraDescription camera_description(const CameraCalibration& c, const CameraDescription& base) {
  CameraDescription d = base;
  d.width_px = c.image_width;
  d.height_px = c.image_height;
  d.hfov_deg = horizontal_fov_deg(c);
  return d;
}

// ---- the zoom table ----

namespace {

// The first point that breaks the table's rules, and why.
std::optional<std::pair<std::size_t, std::string>> zoom_table_problem(
    const std::vector<ZoomTable::Point>& points) {
  if (points.size() < 2) {
    return std::pair{std::size_t{0}, std::string("a zoom table needs at least two points, got ") +
                                         std::to_string(points.size())};
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!std::isfinite(p.zoom) || !std::isfinite(p.hfov_deg)) {
      return std::pair{i, std::string("zoom and field of view must be finite numbers")};
    }
    if (!(p.hfov_deg > 0 && p.hfov_deg < 180)) {
      return std::pair{
          i, "the field of view must be in (0, 180) degrees, got " + shortest(p.hfov_deg)};
    }
    if (i == 0) continue;
    const auto& q = points[i - 1];
    if (!(p.zoom > q.zoom)) {
      return std::pair{i, "zooms must increase strictly along the table: " + shortest(p.zoom) +
                              " after " + shortest(q.zoom)};
    }
    if (!(p.hfov_deg < q.hfov_deg)) {
      return std::pair{i, "fields of view must decrease strictly as the zoom increases: " +
                              shortest(p.hfov_deg) + " after " + shortest(q.hfov_deg)};
    }
  }
  return std::nullopt;
}

double focal(double hfov_deg) {
  return 1.0 / std::tan(hfov_deg * kDeg / 2.0);
}
double fov_of_focal(double f) {
  return 2.0 * std::atan(1.0 / f) / kDeg;
}

}  // namespace

ZoomTable::ZoomTable(std::vector<Point> points) : points_(std::move(points)) {
  if (const auto problem = zoom_table_problem(points_)) {
    throw std::invalid_argument("zoom table point " + std::to_string(problem->first) + ": " +
                                problem->second);
  }
}

ZoomTable ZoomTable::from_yaml(const YAML::Node& node, const common::YamlReader& reader,
                               const std::string& key) {
  if (!node.IsSequence()) reader.fail(node, key, "must be a list of [zoom, hfov_deg] pairs");
  std::vector<Point> points;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const auto pair = reader.numbers(node[i], key + "[" + std::to_string(i) + "]", 2, 2);
    points.push_back({pair[0], pair[1]});
  }
  if (const auto problem = zoom_table_problem(points)) {
    if (points.size() < 2) reader.fail(node, key, problem->second);
    reader.fail(node[problem->first], key + "[" + std::to_string(problem->first) + "]",
                problem->second);
  }
  return ZoomTable(std::move(points));
}

double ZoomTable::hfov_deg(double zoom) const {
  if (!(zoom > points_.front().zoom)) return points_.front().hfov_deg;
  if (!(zoom < points_.back().zoom)) return points_.back().hfov_deg;
  const auto hi = std::upper_bound(points_.begin(), points_.end(), zoom,
                                   [](double z, const Point& p) { return z < p.zoom; });
  const auto lo = hi - 1;
  const double t = (zoom - lo->zoom) / (hi->zoom - lo->zoom);
  const double f0 = focal(lo->hfov_deg);
  const double f1 = focal(hi->hfov_deg);
  return fov_of_focal(f0 + t * (f1 - f0));
}

double ZoomTable::zoom_for_hfov(double hfov_deg) const {
  if (!(hfov_deg < points_.front().hfov_deg)) return points_.front().zoom;
  if (!(hfov_deg > points_.back().hfov_deg)) return points_.back().zoom;
  // Fields of view decrease along the table: the first point narrower than hfov_deg ends the
  // segment.
  const auto hi = std::find_if(points_.begin(), points_.end(),
                               [&](const Point& p) { return p.hfov_deg < hfov_deg; });
  const auto lo = hi - 1;
  const double f0 = focal(lo->hfov_deg);
  const double f1 = focal(hi->hfov_deg);
  const double t = (focal(hfov_deg) - f0) / (f1 - f0);
  return lo->zoom + t * (hi->zoom - lo->zoom);
}

CameraCalibration calibration_at_zoom(const CameraCalibration& c, double calibration_zoom,
                                      double zoom, const ZoomTable* table) {
  if (!(std::isfinite(calibration_zoom) && calibration_zoom > 0 && std::isfinite(zoom) &&
        zoom > 0)) {
    throw std::invalid_argument("zoom " + shortest(zoom) + " at a calibration zoom of " +
                                shortest(calibration_zoom) + ": both must be positive");
  }
  const double scale = table
                           ? focal(table->hfov_deg(zoom)) / focal(table->hfov_deg(calibration_zoom))
                           : zoom / calibration_zoom;
  CameraCalibration out = c;
  out.K[0] *= scale;
  out.K[4] *= scale;
  for (std::size_t i : {0, 3, 5, 7}) out.P[i] *= scale;
  return out;
}

}  // namespace lookout::drivers::camera
