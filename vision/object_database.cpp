#include "vision/object_database.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/yaml_reader.hpp"
#include "vision/threshold.hpp"

namespace lookout::vision {
namespace {

// Histograms of equal length (scale histograms, bin weights) as the rows of one matrix, and back.
cv::Mat as_rows(const std::vector<CooccurrenceHistogram>& histograms) {
  cv::Mat rows(static_cast<int>(histograms.size()), static_cast<int>(histograms.front().size()),
               CV_64F);
  for (size_t i = 0; i < histograms.size(); ++i) {
    cv::Mat(histograms[i], true).reshape(1, 1).copyTo(rows.row(static_cast<int>(i)));
  }
  return rows;
}

std::vector<CooccurrenceHistogram> from_rows(const cv::Mat& rows) {
  std::vector<CooccurrenceHistogram> out;
  for (int i = 0; i < rows.rows; ++i) {
    const double* row = rows.ptr<double>(i);
    out.emplace_back(row, row + rows.cols);
  }
  return out;
}

bool valid_name(const std::string& name) {
  return !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

}  // namespace

namespace {

// One photo's model: scaled to fit the camera image when the options say so, its RFCH model,
// background weights, SIFT features and threshold. `which` names the photo in errors.
PhotoModel train_photo(const cv::Mat& image, const std::optional<cv::Rect>& region,
                       const ObjectTrainingInput& input, const std::string& which,
                       const VisionOptions& options) {
  if (image.empty()) throw std::invalid_argument("training: empty image for " + which);
  const cv::Rect bounds(0, 0, image.cols, image.rows);
  const cv::Rect roi = region.value_or(bounds);
  if (roi.area() <= 0 || (roi & bounds) != roi) {
    throw std::invalid_argument("training: region of interest outside the image for " + which);
  }
  PhotoModel m;
  m.training_image = image.clone();
  m.roi = roi;
  const double fit = std::min({1.0, static_cast<double>(options.image_width_px) / roi.width,
                               static_cast<double>(options.image_height_px) / roi.height});
  if (options.training_fit_camera_image && fit < 1.0) {
    cv::resize(image, m.training_image, cv::Size(), fit, fit, cv::INTER_AREA);
    const cv::Rect scaled(static_cast<int>(std::floor(roi.x * fit)),
                          static_cast<int>(std::floor(roi.y * fit)),
                          std::max(1, static_cast<int>(std::lround(roi.width * fit))),
                          std::max(1, static_cast<int>(std::lround(roi.height * fit))));
    m.roi = scaled & cv::Rect(0, 0, m.training_image.cols, m.training_image.rows);
  }
  m.rfch = learn_rfch_model(m.training_image, m.roi, options.rfch);
  learn_background_weights(m.rfch, input.backgrounds, options.rfch.background_weight,
                           cv::Size(options.image_width_px, options.image_height_px));
  cv::Mat mask = cv::Mat::zeros(m.training_image.size(), CV_8U);
  mask(m.roi).setTo(255);
  m.sift = extract_sift(m.training_image, mask);
  if (m.sift.size() == 0) {
    throw std::invalid_argument("training: no SIFT features in the training region of " + which);
  }
  if (input.manual_threshold) {
    m.threshold = *input.manual_threshold;
    m.threshold_method = "manual";
  } else {
    m.threshold =
        automatic_threshold(m.rfch, m.training_image(m.roi), input.backgrounds, options).threshold;
    m.threshold_method = "automatic";
  }
  return m;
}

}  // namespace

ObjectModel train_object(const ObjectTrainingInput& input, const VisionOptions& options) {
  options.validate();
  if (!valid_name(input.name)) {
    throw std::invalid_argument("training: object name '" + input.name +
                                "' must be 1-64 letters, digits, '_' or '-'");
  }
  if (input.image.empty()) throw std::invalid_argument("training: empty image for " + input.name);
  if (!(input.width_m > 0.0) || !(input.height_m > 0.0)) {
    throw std::invalid_argument("training: width_m and height_m must be positive for " +
                                input.name);
  }
  if (input.more_photos.size() + 1 > kMaxPhotosPerObject) {
    throw std::invalid_argument("training: " + std::to_string(input.more_photos.size() + 1) +
                                " photos of " + input.name + ", at most " +
                                std::to_string(kMaxPhotosPerObject) + " are trained");
  }
  if (input.manual_threshold &&
      !(*input.manual_threshold >= 0.0 && *input.manual_threshold <= 1.0)) {
    throw std::invalid_argument("training: manual threshold must be in [0, 1]");
  }
  ObjectModel m;
  static_cast<PhotoModel&>(m) = train_photo(input.image, input.roi, input, input.name, options);
  m.name = input.name;
  m.width_m = input.width_m;
  m.height_m = input.height_m;
  for (size_t i = 0; i < input.more_photos.size(); ++i) {
    const TrainingPhoto& p = input.more_photos[i];
    m.more_photos.push_back(train_photo(
        p.image, p.roi, input, input.name + " (photo " + std::to_string(i + 2) + ")", options));
  }
  return m;
}

bool trained_with(const ObjectModel& model, const VisionOptions& options) {
  const RfchOptions& o = options.rfch;
  for (size_t i = 0; i < model.photo_count(); ++i) {
    const PhotoModel& p = model.photo(i);
    const RfchModel& r = p.rfch;
    const auto kept =
        std::count_if(o.training_scales.begin(), o.training_scales.end(),
                      [&](double s) { return training_scale_learned(p.roi.size(), s); });
    const size_t histograms = o.best_training_scale && kept > 1 ? static_cast<size_t>(kept) : 1;
    if (!(r.fields == o.fields && r.label_stride == o.label_stride_px &&
          r.radius_px == o.radius_px && r.clusters() == o.clusters &&
          r.normalize_by_smaller_mass == o.normalize_by_smaller_mass &&
          r.scale_mass_tolerance == o.scale_mass_tolerance &&
          r.scale_histograms.size() + 1 == histograms &&
          r.bin_weights.empty() == !(o.background_weight > 0.0) &&
          r.frame_background_weight == o.frame_background_weight &&
          r.training_gains == o.training_gains)) {
      return false;
    }
  }
  return true;
}

void ObjectDatabase::add(ObjectModel model) {
  for (auto& o : objects_) {
    if (o.name == model.name) {
      o = std::move(model);
      return;
    }
  }
  objects_.push_back(std::move(model));
}

const ObjectModel* ObjectDatabase::find(const std::string& name) const {
  for (const auto& o : objects_) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

const ObjectModel& ObjectDatabase::get(const std::string& name) const {
  const ObjectModel* o = find(name);
  if (o == nullptr) throw std::out_of_range("object database: no object named '" + name + "'");
  return *o;
}

std::vector<std::string> ObjectDatabase::names() const {
  std::vector<std::string> out;
  for (const auto& o : objects_) out.push_back(o.name);
  return out;
}

namespace {

constexpr int kFormatVersion = 3;
// Bounds checked before anything is allocated: a matrix's elements (the descriptors of 131072 key
// points) and a file's bytes (so a matrix's data, whose length is checked against its shape
// before it is decoded, is at most 24 MiB). The box of the tests, 681 key points and 80 clusters,
// is 0.38 MB.
constexpr std::int64_t kMaxElements = std::int64_t{1} << 24;
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{32} << 20;
constexpr const char* kVersion1 =
    "version 1 of the object database format (OpenCV FileStorage) is no longer read: retrain the "
    "database (lookout-train into a new directory; the vision component retrains a cache it "
    "cannot load)";
constexpr const char* kVersion2 =
    "version 2 of the object database format (matrices as lists of numbers) is no longer read: "
    "retrain the database (lookout-train into a new directory; the vision component retrains a "
    "cache it cannot load)";
constexpr const char* kBinaryTag = "tag:yaml.org,2002:binary";  // !!binary

[[noreturn]] void raise_error(const std::string& file, int line, const std::string& key,
                              const std::string& message) {
  throw DatabaseError(file + ":" + std::to_string(line) + ": " + key + ": " + message);
}

template <typename T>
constexpr const char* type_name() {
  static_assert(std::numeric_limits<T>::is_iec559 && (sizeof(T) == 4 || sizeof(T) == 8));
  return sizeof(T) == 4 ? "f32" : "f64";
}

// Each `width`-byte value of `data` from one byte order to the other.
void swap_bytes(unsigned char* data, std::size_t size, std::size_t width) {
  for (std::size_t i = 0; i + width <= size; i += width) std::reverse(data + i, data + i + width);
}

// A matrix as {rows: R, cols: C, type: f32|f64|u8, data: !!binary BASE64}, its values
// little-endian. With `bytes_if_whole`, as type u8 (a byte a value) when every value is a whole
// number in [0, 255], as SIFT's descriptors are.
template <typename T>
void emit_matrix(YAML::Emitter& out, const char* key, const cv::Mat& m,
                 bool bytes_if_whole = false) {
  if (m.type() != cv::DataType<T>::type) {
    throw DatabaseError(std::string("cannot write ") + key + ": not a " +
                        (sizeof(T) == 4 ? "CV_32F" : "CV_64F") + " matrix");
  }
  cv::Mat values = m.isContinuous() ? m : m.clone();
  const char* type = type_name<T>();
  if (bytes_if_whole && !values.empty() && std::all_of(values.begin<T>(), values.end<T>(), [](T v) {
        return v >= 0 && v <= 255 && v == std::floor(v) && !std::signbit(v);
      })) {
    cv::Mat bytes;
    values.convertTo(bytes, CV_8U);
    values = bytes;
    type = "u8";
  }
  std::vector<unsigned char> bytes(values.datastart, values.dataend);
  if constexpr (std::endian::native == std::endian::big) {
    swap_bytes(bytes.data(), bytes.size(), values.elemSize());
  }
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "rows" << YAML::Value << m.rows << YAML::Key << "cols" << YAML::Value
      << m.cols << YAML::Key << "type" << YAML::Value << type;
  out << YAML::Key << "data" << YAML::Value << YAML::Binary(bytes.data(), bytes.size());
  out << YAML::EndMap;
}

void write_file(const std::filesystem::path& path, const YAML::Emitter& out) {
  if (!out.good()) throw DatabaseError(path.string() + ": cannot write: " + out.GetLastError());
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << out.c_str() << '\n';
  file.close();
  if (!file) throw DatabaseError("cannot write " + path.string());
}

YAML::Emitter& begin_document(YAML::Emitter& out) {
  out.SetFloatPrecision(9);  // float and double values read back exactly
  out.SetDoublePrecision(17);
  return out << YAML::BeginMap;
}

// The training image of photo `i` (0: the first) of object `name`.
std::string photo_file_name(const std::string& name, size_t i) {
  return i == 0 ? name + ".png" : name + "." + std::to_string(i) + ".png";
}

// One photo's keys of an entry: roi, threshold, threshold_method, rfch, sift.
void emit_photo(YAML::Emitter& out, const PhotoModel& o) {
  out << YAML::Key << "roi" << YAML::Value << YAML::Flow << YAML::BeginSeq << o.roi.x << o.roi.y
      << o.roi.width << o.roi.height << YAML::EndSeq;
  out << YAML::Key << "threshold" << YAML::Value << o.threshold;
  out << YAML::Key << "threshold_method" << YAML::Value << o.threshold_method;
  const auto& r = o.rfch;
  out << YAML::Key << "rfch" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "normalized_colour" << YAML::Value
      << static_cast<int>(r.fields.normalized_colour);
  out << YAML::Key << "intensity" << YAML::Value << static_cast<int>(r.fields.intensity);
  out << YAML::Key << "gradient_magnitude" << YAML::Value
      << static_cast<int>(r.fields.gradient_magnitude);
  out << YAML::Key << "laplacian" << YAML::Value << static_cast<int>(r.fields.laplacian);
  out << YAML::Key << "scales_px" << YAML::Value << YAML::Flow << r.fields.scales_px;
  out << YAML::Key << "normalize_by_smaller_mass" << YAML::Value
      << static_cast<int>(r.normalize_by_smaller_mass);
  out << YAML::Key << "scale_mass_tolerance" << YAML::Value << r.scale_mass_tolerance;
  out << YAML::Key << "frame_background_weight" << YAML::Value << r.frame_background_weight;
  out << YAML::Key << "intensity_weight" << YAML::Value << r.fields.intensity_weight;
  out << YAML::Key << "derivative_weight" << YAML::Value << r.fields.derivative_weight;
  out << YAML::Key << "radius_px" << YAML::Value << r.radius_px;
  out << YAML::Key << "label_stride_px" << YAML::Value << r.label_stride;
  out << YAML::Key << "rejection_distance" << YAML::Value << r.rejection_distance;
  emit_matrix<float>(out, "centres", r.centres);
  emit_matrix<double>(out, "histogram", cv::Mat(r.histogram, true).reshape(1, 1));
  if (!r.scale_histograms.empty())
    emit_matrix<double>(out, "scale_histograms", as_rows(r.scale_histograms));
  if (!r.bin_weights.empty()) emit_matrix<double>(out, "bin_weights", as_rows(r.bin_weights));
  out << YAML::Key << "training_gains" << YAML::Value << YAML::Flow << r.training_gains;
  out << YAML::EndMap;
  out << YAML::Key << "sift" << YAML::Value << YAML::BeginMap;
  cv::Mat keypoints(static_cast<int>(o.sift.keypoints.size()), 7, CV_64F);
  for (int i = 0; i < keypoints.rows; ++i) {
    const cv::KeyPoint& k = o.sift.keypoints[static_cast<std::size_t>(i)];
    double* row = keypoints.ptr<double>(i);
    row[0] = k.pt.x;
    row[1] = k.pt.y;
    row[2] = k.size;
    row[3] = k.angle;
    row[4] = k.response;
    row[5] = k.octave;
    row[6] = k.class_id;
  }
  emit_matrix<double>(out, "keypoints", keypoints);
  emit_matrix<float>(out, "descriptors", o.sift.descriptors, true);
  out << YAML::EndMap;
}

}  // namespace

void ObjectDatabase::save(const std::filesystem::path& dir) const {
  std::filesystem::create_directories(dir);
  {
    YAML::Emitter out;
    begin_document(out);
    out << YAML::Key << "format" << YAML::Value << "lookout-object-database";
    out << YAML::Key << "version" << YAML::Value << kFormatVersion;
    out << YAML::Key << "objects" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& o : objects_) out << o.name;
    out << YAML::EndSeq << YAML::EndMap;
    write_file(dir / "objects.yaml", out);
  }
  for (const auto& o : objects_) {
    const auto png = dir / (o.name + ".png");
    if (!cv::imwrite(png.string(), o.training_image))
      throw DatabaseError("cannot write " + png.string());
    for (size_t i = 0; i < o.more_photos.size(); ++i) {
      const auto more = dir / photo_file_name(o.name, i + 1);
      if (!cv::imwrite(more.string(), o.more_photos[i].training_image))
        throw DatabaseError("cannot write " + more.string());
    }
    YAML::Emitter out;
    begin_document(out);
    out << YAML::Key << "name" << YAML::Value << o.name;
    out << YAML::Key << "width_m" << YAML::Value << o.width_m;
    out << YAML::Key << "height_m" << YAML::Value << o.height_m;
    emit_photo(out, o);
    if (!o.more_photos.empty()) {
      out << YAML::Key << "more_photos" << YAML::Value << YAML::BeginSeq;
      for (const auto& p : o.more_photos) {
        out << YAML::BeginMap;
        emit_photo(out, p);
        out << YAML::EndMap;
      }
      out << YAML::EndSeq;
    }
    out << YAML::EndMap;
    write_file(dir / (o.name + ".yaml"), out);
  }
}

namespace {

// Base64 (RFC 4648): each character's value, -1 when it is not of the alphabet.
constexpr std::array<int, 256> kBase64 = [] {
  std::array<int, 256> values{};
  values.fill(-1);
  const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  for (int i = 0; i < 64; ++i) values[static_cast<unsigned char>(alphabet[i])] = i;
  return values;
}();

bool yaml_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

// The number of bytes base64 `text` decodes to: groups of 4 characters of the alphabet, the last
// one padded with '=' when the bytes are not a multiple of 3, white space anywhere. Otherwise
// nothing, and `why` says what is wrong.
std::optional<std::size_t> base64_size(const std::string& text, std::string& why) {
  std::size_t digits = 0;
  std::size_t padding = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (yaml_space(text[i])) continue;
    if (c == '=') {
      ++padding;
    } else if (kBase64[c] < 0 || padding > 0) {
      why = "character " + std::to_string(i + 1) + " is " +
            (c >= 0x20 && c < 0x7f ? "'" + std::string(1, text[i]) + "'"
                                   : "byte " + std::to_string(c)) +
            (padding > 0 ? ", after the '=' padding" : "");
      return std::nullopt;
    } else {
      ++digits;
    }
  }
  const std::size_t rest = digits % 4;
  if (!((rest == 0 && padding == 0) || (rest == 2 && padding == 2) ||
        (rest == 3 && padding == 1))) {
    why = std::to_string(digits) + " characters and " + std::to_string(padding) +
          " '=' are not whole groups of 4";
    return std::nullopt;
  }
  return digits / 4 * 3 + (rest == 0 ? 0 : rest - 1);
}

// Decodes `text`, which base64_size accepted, into its bytes at `out`.
void decode_base64(const std::string& text, unsigned char* out) {
  std::uint32_t bits = 0;
  int count = 0;
  for (const char ch : text) {
    const int v = kBase64[static_cast<unsigned char>(ch)];
    if (v < 0) continue;  // white space, padding
    bits = (bits << 6) | static_cast<std::uint32_t>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      *out++ = static_cast<unsigned char>(bits >> count);
    }
  }
}

// The project's YAML reader, its errors DatabaseErrors ("FILE:LINE: KEY: MESSAGE"), with the
// range and matrix checks of a database entry.
class EntryReader : public common::YamlReader {
 public:
  explicit EntryReader(std::string file) : YamlReader(std::move(file), raise_error) {}
  using YamlReader::integer;

  // The file's root mapping. A file of OpenCV's FileStorage (version 1) says so; a file too large
  // for a database is refused before it is read.
  YAML::Node load(const std::filesystem::path& path, const std::string& version_key) const {
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(path, ec);
    if (ec) raise_error(file(), 0, "(file)", "cannot open the file");
    if (bytes > kMaxFileBytes) {
      raise_error(file(), 0, "(file)",
                  std::to_string(bytes) + " bytes is more than a database file may hold (" +
                      std::to_string(kMaxFileBytes) + ")");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) raise_error(file(), 0, "(file)", "cannot open the file");
    std::stringstream buffer;
    if (bytes > 0) buffer << in.rdbuf();
    if (in.bad()) raise_error(file(), 0, "(file)", "cannot read the file");
    const std::string text = buffer.str();
    if (text.rfind("%YAML:", 0) == 0) raise_error(file(), 1, version_key, kVersion1);
    try {
      return parse(text, *this);
    } catch (const std::bad_alloc&) {
      raise_error(file(), 0, "(file)", "out of memory reading the file");
    }
  }

  double real(const YAML::Node& map, const std::string& path, const char* key, double lo,
              double hi) const {
    const YAML::Node n = require(map, key, path);
    const std::string at = common::join_key(path, key);
    const double v = number(n, at);
    if (!(v >= lo && v <= hi)) {
      fail(n, at, n.Scalar() + " is out of range [" + text_of(lo) + ", " + text_of(hi) + "]");
    }
    return v;
  }
  int integer(const YAML::Node& map, const std::string& path, const char* key, int lo,
              int hi) const {
    const YAML::Node n = require(map, key, path);
    const std::string at = common::join_key(path, key);
    const int v = YamlReader::integer(n, at);
    if (v < lo || v > hi) {
      fail(n, at,
           std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]");
    }
    return v;
  }
  std::string string(const YAML::Node& map, const char* key) const {
    return text(require(map, key, ""), key);
  }
  // Value `v` of field `field` of key point `i` (a row of matrix `at`) as a float, as an int.
  float keypoint_float(const YAML::Node& at, const std::string& key, int i, const char* field,
                       double v) const {
    if (std::abs(v) > std::numeric_limits<float>::max()) {
      fail(at, keypoint_key(key, i, field), text_of(v) + " is out of the range of a 32-bit float");
    }
    return static_cast<float>(v);
  }
  int keypoint_int(const YAML::Node& at, const std::string& key, int i, const char* field,
                   double v) const {
    if (!(v == std::floor(v) && v >= INT_MIN && v <= INT_MAX)) {
      fail(at, keypoint_key(key, i, field), "must be an integer, got " + text_of(v));
    }
    return static_cast<int>(v);
  }

  // {rows: R, cols: C, type: f32|f64, data: !!binary BASE64} of CV_32F or CV_64F (type u8 too,
  // with `bytes`): the shape is checked against the element limit, and the data's length against
  // the shape, before the matrix is allocated; every value must be finite.
  cv::Mat matrix(const YAML::Node& map, const std::string& path, const char* key, int type,
                 bool bytes = false) const {
    const std::string at = common::join_key(path, key);
    const YAML::Node n = require(map, key, path);
    if (!n.IsMap()) {
      fail(n, at, "must be a matrix {rows: R, cols: C, type: f32|f64, data: !!binary BASE64}");
    }
    allow_keys(n, at, {"rows", "cols", "type", "data"});
    const int limit = static_cast<int>(kMaxElements);
    const int rows = integer(n, at, "rows", 1, limit);
    const int cols = integer(n, at, "cols", 1, limit);
    const std::int64_t elements = std::int64_t{rows} * cols;
    if (elements > kMaxElements) {
      fail(n, at,
           std::to_string(rows) + " x " + std::to_string(cols) + " is more than " +
               std::to_string(kMaxElements) + " elements");
    }
    const std::string name = type == CV_32F ? type_name<float>() : type_name<double>();
    const YAML::Node type_node = require(n, "type", at);
    const std::string written = text(type_node, at + ".type");
    const bool u8 = bytes && written == "u8";
    if (written != name && !u8) {
      fail(type_node, at + ".type",
           "must be " + name + (bytes ? " or u8" : "") + ", got '" + written + "'");
    }
    const YAML::Node data = require(n, "data", at);
    if (data.IsSequence()) {
      fail(data, at + ".data",
           "is a list of numbers, the layout of version 2 of the format: retrain the database");
    }
    if (!data.IsScalar() || data.Tag() != kBinaryTag) {
      fail(data, at + ".data", "must be !!binary base64 data");
    }
    const std::string& base64 = data.Scalar();
    std::string why;
    const std::optional<std::size_t> size = base64_size(base64, why);
    if (!size) fail(data, at + ".data", "is not base64: " + why);
    const int stored = u8 ? CV_8U : type;
    const auto width = static_cast<std::size_t>(CV_ELEM_SIZE(stored));
    const auto expected = static_cast<std::size_t>(elements) * width;
    if (*size != expected) {
      fail(data, at + ".data",
           "holds " + std::to_string(*size) + " bytes, rows x cols " + written + " values are " +
               std::to_string(expected));
    }
    cv::Mat m(rows, cols, stored);
    decode_base64(base64, m.data);
    if (u8) {
      cv::Mat values;
      m.convertTo(values, type);
      return values;
    }
    if constexpr (std::endian::native == std::endian::big) swap_bytes(m.data, expected, width);
    for (std::size_t i = 0; i < m.total(); ++i) {
      const double v = type == CV_32F ? m.ptr<float>()[i] : m.ptr<double>()[i];
      if (!std::isfinite(v)) {
        fail(data, at + ".data[" + std::to_string(i) + "]",
             "must be a finite number, got " + text_of(v));
      }
    }
    return m;
  }

 private:
  static std::string keypoint_key(const std::string& key, int i, const char* field) {
    return key + "[" + std::to_string(i) + "]." + field;
  }
  static std::string text_of(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
};

}  // namespace

namespace {

// One photo's keys of an entry (roi, threshold, threshold_method, rfch, sift) in `root`, whose
// keys are named under `at` ("" for the first photo), and its training image `png`.
PhotoModel read_photo(const EntryReader& in, const YAML::Node& root, const std::string& at,
                      const std::filesystem::path& png, const YAML::Node& name_node) {
  auto key = [&](const char* k) { return common::join_key(at, k); };
  PhotoModel m;
  const YAML::Node roi_node = in.require(root, "roi", at);
  const std::vector<int> roi = in.pixel_rect(roi_node, key("roi"));
  m.roi = cv::Rect(roi[0], roi[1], roi[2], roi[3]);
  m.threshold = in.real(root, at, "threshold", 0.0, 1.0);
  m.threshold_method = in.text(in.require(root, "threshold_method", at), key("threshold_method"));
  if (m.threshold_method != "automatic" && m.threshold_method != "manual") {
    in.fail(root["threshold_method"], key("threshold_method"),
            "must be \"automatic\" or \"manual\"");
  }
  const std::string ra = key("rfch");
  auto rkey = [&](const char* k) { return common::join_key(ra, k); };
  const YAML::Node rfch = in.require(root, "rfch", at);
  in.allow_keys(rfch, ra,
                {"normalized_colour", "intensity", "gradient_magnitude", "laplacian", "scales_px",
                 "intensity_weight", "derivative_weight", "radius_px", "label_stride_px",
                 "normalize_by_smaller_mass", "scale_mass_tolerance", "frame_background_weight",
                 "training_gains", "rejection_distance", "centres", "histogram", "scale_histograms",
                 "bin_weights"});
  RfchModel& r = m.rfch;
  r.fields.normalized_colour = in.integer(rfch, ra, "normalized_colour", 0, 1) != 0;
  r.fields.intensity = in.integer(rfch, ra, "intensity", 0, 1) != 0;
  r.fields.gradient_magnitude = in.integer(rfch, ra, "gradient_magnitude", 0, 1) != 0;
  r.fields.laplacian = in.integer(rfch, ra, "laplacian", 0, 1) != 0;
  const YAML::Node scales_node = in.require(rfch, "scales_px", ra);
  r.fields.scales_px = in.numbers(scales_node, rkey("scales_px"), 1, 4);
  for (double s : r.fields.scales_px) {
    if (!(s >= 0.3 && s <= 16.0)) in.fail(scales_node, rkey("scales_px"), "must be in [0.3, 16]");
  }
  r.fields.derivative_weight = in.real(rfch, ra, "derivative_weight", 0.0, 100.0);
  // Optional: intensity at full weight when absent.
  r.fields.intensity_weight =
      rfch["intensity_weight"] ? in.real(rfch, ra, "intensity_weight", 0.0, 100.0) : 1.0;
  r.radius_px = in.integer(rfch, ra, "radius_px", 1, 64);
  // Optional: every pixel labelled when absent.
  r.label_stride = rfch["label_stride_px"]
                       ? in.integer(rfch, ra, "label_stride_px", 1, std::min(8, r.radius_px))
                       : 1;
  r.normalize_by_smaller_mass = in.integer(rfch, ra, "normalize_by_smaller_mass", 0, 1) != 0;
  // Optional: none when absent.
  r.scale_mass_tolerance =
      rfch["scale_mass_tolerance"] ? in.real(rfch, ra, "scale_mass_tolerance", 0.0, 1000.0) : 0.0;
  if (r.scale_mass_tolerance > 0.0 && r.scale_mass_tolerance < 1.0) {
    in.fail(rfch["scale_mass_tolerance"], rkey("scale_mass_tolerance"),
            "must be 0 (none) or at least 1");
  }
  // Optional: none when absent, so the object votes as its threshold was learned.
  r.frame_background_weight = rfch["frame_background_weight"]
                                  ? in.real(rfch, ra, "frame_background_weight", 0.0, 1000.0)
                                  : 0.0;
  // Optional: the photo's brightness alone when absent (written before the gains were learned).
  if (const YAML::Node gains = rfch["training_gains"]) {
    r.training_gains = in.numbers(gains, rkey("training_gains"), 1, 4);
    for (double g : r.training_gains) {
      if (!(g >= 0.3 && g <= 2.0)) in.fail(gains, rkey("training_gains"), "must be in [0.3, 2]");
    }
  }
  r.rejection_distance = static_cast<float>(in.real(rfch, ra, "rejection_distance", 0.0, 1e6));
  r.centres = in.matrix(rfch, ra, "centres", CV_32F);
  const int d = descriptor_length(r.fields);
  if (r.centres.cols != d) {
    in.fail(rfch["centres"], rkey("centres"),
            "has " + std::to_string(r.centres.cols) + " columns, the receptive fields give " +
                std::to_string(d));
  }
  if (r.centres.rows < 2 || r.centres.rows > 255) {
    in.fail(rfch["centres"], rkey("centres"), "needs 2 to 255 rows");
  }
  const cv::Mat hist = in.matrix(rfch, ra, "histogram", CV_64F);
  const auto bins = static_cast<std::size_t>(tri_size(r.centres.rows));
  if (hist.total() != bins) {
    in.fail(rfch["histogram"], rkey("histogram"),
            "has " + std::to_string(hist.total()) + " bins, expected " + std::to_string(bins));
  }
  r.histogram.assign(hist.ptr<double>(), hist.ptr<double>() + hist.total());
  for (double v : r.histogram) {
    if (!(v >= 0.0)) in.fail(rfch["histogram"], rkey("histogram"), "holds a negative value");
  }
  // Optional: one histogram (averaged over the training scales) when absent.
  if (rfch["scale_histograms"]) {
    const cv::Mat scales = in.matrix(rfch, ra, "scale_histograms", CV_64F);
    if (static_cast<std::size_t>(scales.cols) != bins || scales.rows < 1 || scales.rows > 8) {
      in.fail(rfch["scale_histograms"], rkey("scale_histograms"),
              "needs 1 to 8 rows of " + std::to_string(bins) + " bins");
    }
    r.scale_histograms = from_rows(scales);
    for (double v : cv::Mat_<double>(scales)) {
      if (!(v >= 0.0)) {
        in.fail(rfch["scale_histograms"], rkey("scale_histograms"), "holds a negative value");
      }
    }
  }
  // Optional: every bin weighs 1 when absent.
  if (rfch["bin_weights"]) {
    const cv::Mat weights = in.matrix(rfch, ra, "bin_weights", CV_64F);
    const int rows = static_cast<int>(r.scale_histograms.size()) + 1;
    if (static_cast<std::size_t>(weights.cols) != bins || weights.rows != rows) {
      in.fail(rfch["bin_weights"], rkey("bin_weights"),
              "needs " + std::to_string(rows) + " rows of " + std::to_string(bins) + " bins");
    }
    r.bin_weights = from_rows(weights);
    for (double v : cv::Mat_<double>(weights)) {
      if (!(v >= 0.0 && v <= 1.0)) {
        in.fail(rfch["bin_weights"], rkey("bin_weights"), "holds a value outside [0, 1]");
      }
    }
  }
  const std::string sa = key("sift");
  const YAML::Node sift = in.require(root, "sift", at);
  in.allow_keys(sift, sa, {"keypoints", "descriptors"});
  const cv::Mat keypoints = in.matrix(sift, sa, "keypoints", CV_64F);
  const YAML::Node keypoints_node = sift["keypoints"];
  const std::string ka = common::join_key(sa, "keypoints");
  if (keypoints.cols != 7) {
    in.fail(keypoints_node, ka,
            "has " + std::to_string(keypoints.cols) +
                " columns, must be 7: [x, y, size, angle, response, octave, class_id]");
  }
  m.sift.keypoints.reserve(static_cast<std::size_t>(keypoints.rows));
  for (int i = 0; i < keypoints.rows; ++i) {
    const double* k = keypoints.ptr<double>(i);
    cv::KeyPoint p;
    p.pt.x = in.keypoint_float(keypoints_node, ka, i, "x", k[0]);
    p.pt.y = in.keypoint_float(keypoints_node, ka, i, "y", k[1]);
    p.size = in.keypoint_float(keypoints_node, ka, i, "size", k[2]);
    p.angle = in.keypoint_float(keypoints_node, ka, i, "angle", k[3]);
    p.response = in.keypoint_float(keypoints_node, ka, i, "response", k[4]);
    p.octave = in.keypoint_int(keypoints_node, ka, i, "octave", k[5]);
    p.class_id = in.keypoint_int(keypoints_node, ka, i, "class_id", k[6]);
    m.sift.keypoints.push_back(p);
  }
  m.sift.descriptors = in.matrix(sift, sa, "descriptors", CV_32F, true);
  if (m.sift.descriptors.rows != static_cast<int>(m.sift.keypoints.size()) ||
      m.sift.descriptors.cols != 128) {
    in.fail(sift["descriptors"], common::join_key(sa, "descriptors"),
            "must have one 128-wide row per key point (" + std::to_string(m.sift.keypoints.size()) +
                " key points, " + std::to_string(m.sift.descriptors.rows) + " x " +
                std::to_string(m.sift.descriptors.cols) + ")");
  }
  m.training_image = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  if (m.training_image.empty()) {
    in.fail(name_node, at.empty() ? "name" : at,
            "training image " + png.string() + " is missing or unreadable");
  }
  if ((m.roi & cv::Rect(0, 0, m.training_image.cols, m.training_image.rows)) != m.roi ||
      m.roi.area() <= 0) {
    in.fail(roi_node, key("roi"),
            "is not inside the " + std::to_string(m.training_image.cols) + "x" +
                std::to_string(m.training_image.rows) + " training image");
  }
  return m;
}

}  // namespace

ObjectModel ObjectDatabase::load_entry(const std::filesystem::path& path) {
  const EntryReader in(path.string());
  const YAML::Node root = in.load(path, "(format)");
  in.allow_keys(root, "",
                {"name", "width_m", "height_m", "roi", "threshold", "threshold_method", "rfch",
                 "sift", "more_photos"});
  ObjectModel m;
  m.name = in.string(root, "name");
  if (!valid_name(m.name))
    in.fail(root["name"], "name", "'" + m.name + "' is not a valid object name");
  m.width_m = in.real(root, "", "width_m", 1e-4, 100.0);
  m.height_m = in.real(root, "", "height_m", 1e-4, 100.0);
  const auto dir = path.parent_path();
  static_cast<PhotoModel&>(m) =
      read_photo(in, root, "", dir / photo_file_name(m.name, 0), root["name"]);
  // Optional: the object's other photos; one photo when absent.
  if (root["more_photos"]) {
    const YAML::Node more = in.list(root, "more_photos", "", true);
    if (more.size() < 1 || more.size() + 1 > kMaxPhotosPerObject) {
      in.fail(more, "more_photos",
              "needs 1 to " + std::to_string(kMaxPhotosPerObject - 1) + " photos, got " +
                  std::to_string(more.size()));
    }
    for (std::size_t i = 0; i < more.size(); ++i) {
      const std::string at = "more_photos[" + std::to_string(i) + "]";
      const YAML::Node node = more[i];
      if (!node.IsMap())
        in.fail(node, at, "must be a map {roi, threshold, threshold_method, rfch, sift}");
      in.allow_keys(node, at, {"roi", "threshold", "threshold_method", "rfch", "sift"});
      m.more_photos.push_back(read_photo(in, node, at, dir / photo_file_name(m.name, i + 1), node));
    }
  }
  return m;
}

ObjectDatabase ObjectDatabase::load(const std::filesystem::path& dir) {
  const auto index = dir / "objects.yaml";
  const EntryReader in(index.string());
  const YAML::Node root = in.load(index, "version");
  in.allow_keys(root, "", {"format", "version", "objects"});
  if (in.string(root, "format") != "lookout-object-database") {
    in.fail(root["format"], "format", "must be \"lookout-object-database\"");
  }
  const YAML::Node version = in.require(root, "version", "");
  const int v = in.integer(version, "version");
  if (v == 1) in.fail(version, "version", kVersion1);
  if (v == 2) in.fail(version, "version", kVersion2);
  if (v != kFormatVersion) {
    in.fail(version, "version",
            std::to_string(v) + " is not a version this build reads (" +
                std::to_string(kFormatVersion) + ")");
  }
  const YAML::Node objects = in.list(root, "objects", "", true);
  ObjectDatabase db;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const YAML::Node node = objects[i];
    const std::string at = "objects[" + std::to_string(i) + "]";
    const std::string name = in.text(node, at);
    if (!valid_name(name)) in.fail(node, at, "'" + name + "' is not a valid object name");
    if (db.find(name)) in.fail(node, at, "'" + name + "' is named twice");
    const auto entry = dir / (name + ".yaml");
    ObjectModel m = load_entry(entry);
    if (m.name != name) {
      in.fail(node, at,
              "names '" + name + "', whose entry " + entry.string() + " is named '" + m.name + "'");
    }
    db.add(std::move(m));
  }
  return db;
}

}  // namespace lookout::vision
