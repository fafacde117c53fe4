#include "vision/object_database.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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
  const cv::Rect bounds(0, 0, input.image.cols, input.image.rows);
  const cv::Rect roi = input.roi.value_or(bounds);
  if (roi.area() <= 0 || (roi & bounds) != roi) {
    throw std::invalid_argument("training: region of interest outside the image for " + input.name);
  }
  ObjectModel m;
  m.name = input.name;
  m.width_m = input.width_m;
  m.height_m = input.height_m;
  m.training_image = input.image.clone();
  m.roi = roi;
  const double fit = std::min({1.0, static_cast<double>(options.image_width_px) / roi.width,
                               static_cast<double>(options.image_height_px) / roi.height});
  if (options.training_fit_camera_image && fit < 1.0) {
    cv::resize(input.image, m.training_image, cv::Size(), fit, fit, cv::INTER_AREA);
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
    throw std::invalid_argument("training: no SIFT features in the training region of " +
                                input.name);
  }
  if (input.manual_threshold) {
    if (!(*input.manual_threshold >= 0.0 && *input.manual_threshold <= 1.0)) {
      throw std::invalid_argument("training: manual threshold must be in [0, 1]");
    }
    m.threshold = *input.manual_threshold;
    m.threshold_method = "manual";
  } else {
    m.threshold =
        automatic_threshold(m.rfch, m.training_image(m.roi), input.backgrounds, options).threshold;
    m.threshold_method = "automatic";
  }
  return m;
}

bool trained_with(const ObjectModel& model, const VisionOptions& options) {
  const RfchModel& r = model.rfch;
  const RfchOptions& o = options.rfch;
  const auto kept =
      std::count_if(o.training_scales.begin(), o.training_scales.end(),
                    [&](double s) { return training_scale_learned(model.roi.size(), s); });
  const size_t histograms = o.best_training_scale && kept > 1 ? static_cast<size_t>(kept) : 1;
  return r.fields == o.fields && r.label_stride == o.label_stride_px &&
         r.radius_px == o.radius_px && r.clusters() == o.clusters &&
         r.normalize_by_smaller_mass == o.normalize_by_smaller_mass &&
         r.scale_mass_tolerance == o.scale_mass_tolerance &&
         r.scale_histograms.size() + 1 == histograms &&
         r.bin_weights.empty() == !(o.background_weight > 0.0) &&
         r.frame_background_weight == o.frame_background_weight;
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

void ObjectDatabase::save(const std::filesystem::path& dir) const {
  std::filesystem::create_directories(dir);
  {
    cv::FileStorage fs((dir / "objects.yaml").string(), cv::FileStorage::WRITE);
    if (!fs.isOpened()) throw DatabaseError("cannot write " + (dir / "objects.yaml").string());
    fs << "format"
       << "lookout-object-database"
       << "version" << 1 << "objects"
       << "[";
    for (const auto& o : objects_) fs << o.name;
    fs << "]";
  }
  for (const auto& o : objects_) {
    const auto png = dir / (o.name + ".png");
    if (!cv::imwrite(png.string(), o.training_image))
      throw DatabaseError("cannot write " + png.string());
    cv::FileStorage fs((dir / (o.name + ".yaml")).string(), cv::FileStorage::WRITE);
    if (!fs.isOpened()) throw DatabaseError("cannot write entry for " + o.name);
    fs << "name" << o.name << "width_m" << o.width_m << "height_m" << o.height_m;
    fs << "roi"
       << "[" << o.roi.x << o.roi.y << o.roi.width << o.roi.height << "]";
    fs << "threshold" << o.threshold << "threshold_method" << o.threshold_method;
    const auto& r = o.rfch;
    fs << "rfch"
       << "{";
    fs << "normalized_colour" << static_cast<int>(r.fields.normalized_colour) << "intensity"
       << static_cast<int>(r.fields.intensity) << "gradient_magnitude"
       << static_cast<int>(r.fields.gradient_magnitude) << "laplacian"
       << static_cast<int>(r.fields.laplacian);
    fs << "scales_px"
       << "[";
    for (double s : r.fields.scales_px) fs << s;
    fs << "]";
    fs << "normalize_by_smaller_mass" << static_cast<int>(r.normalize_by_smaller_mass);
    fs << "scale_mass_tolerance" << r.scale_mass_tolerance;
    fs << "frame_background_weight" << r.frame_background_weight;
    fs << "intensity_weight" << r.fields.intensity_weight;
    fs << "derivative_weight" << r.fields.derivative_weight << "radius_px" << r.radius_px
       << "label_stride_px" << r.label_stride << "rejection_distance"
       << static_cast<double>(r.rejection_distance) << "centres" << r.centres << "histogram"
       << cv::Mat(r.histogram, true).reshape(1, 1);
    if (!r.scale_histograms.empty()) fs << "scale_histograms" << as_rows(r.scale_histograms);
    if (!r.bin_weights.empty()) fs << "bin_weights" << as_rows(r.bin_weights);
    fs << "}";
    fs << "sift"
       << "{";
    cv::write(fs, "keypoints", o.sift.keypoints);
    fs << "descriptors" << o.sift.descriptors;
    fs << "}";
  }
}

namespace {

class EntryReader {
 public:
  explicit EntryReader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw DatabaseError(file_ + ": key '" + key + "' " + what);
  }
  cv::FileNode require(const cv::FileNode& parent, const std::string& parent_key,
                       const std::string& key) const {
    const cv::FileNode n = parent[key];
    if (n.empty() || n.isNone()) fail(parent_key + key, "is missing");
    return n;
  }
  double real(const cv::FileNode& parent, const std::string& prefix, const std::string& key,
              double lo, double hi) const {
    const cv::FileNode n = require(parent, prefix, key);
    if (!n.isReal() && !n.isInt()) fail(prefix + key, "must be a number");
    const double v = static_cast<double>(n);
    if (!(v >= lo && v <= hi) || !std::isfinite(v)) {
      fail(prefix + key, "= " + std::to_string(v) + " is out of range [" + std::to_string(lo) +
                             ", " + std::to_string(hi) + "]");
    }
    return v;
  }
  int integer(const cv::FileNode& parent, const std::string& prefix, const std::string& key, int lo,
              int hi) const {
    const cv::FileNode n = require(parent, prefix, key);
    if (!n.isInt()) fail(prefix + key, "must be an integer");
    const int v = static_cast<int>(n);
    if (v < lo || v > hi) {
      fail(prefix + key, "= " + std::to_string(v) + " is out of range [" + std::to_string(lo) +
                             ", " + std::to_string(hi) + "]");
    }
    return v;
  }
  std::string string(const cv::FileNode& parent, const std::string& key) const {
    const cv::FileNode n = require(parent, "", key);
    if (!n.isString()) fail(key, "must be a string");
    return static_cast<std::string>(n);
  }
  cv::Mat matrix(const cv::FileNode& parent, const std::string& prefix, const std::string& key,
                 int type) const {
    const cv::FileNode n = require(parent, prefix, key);
    cv::Mat m;
    try {
      n >> m;
    } catch (const cv::Exception&) {
      fail(prefix + key, "is not a matrix");
    }
    if (m.empty() || m.type() != type)
      fail(prefix + key, "is not a non-empty matrix of the right type");
    return m;
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace

ObjectModel ObjectDatabase::load_entry(const std::filesystem::path& path) {
  const std::string file = path.string();
  cv::FileStorage fs;
  try {
    if (!fs.open(file, cv::FileStorage::READ)) throw DatabaseError(file + ": cannot open");
  } catch (const cv::Exception& e) {
    throw DatabaseError(file + ": not a valid YAML entry (" + e.err + ")");
  }
  const EntryReader in(file);
  const cv::FileNode root = fs.root();
  ObjectModel m;
  m.name = in.string(root, "name");
  if (!valid_name(m.name)) in.fail("name", "'" + m.name + "' is not a valid object name");
  m.width_m = in.real(root, "", "width_m", 1e-4, 100.0);
  m.height_m = in.real(root, "", "height_m", 1e-4, 100.0);
  const cv::FileNode roi = in.require(root, "", "roi");
  if (!roi.isSeq() || roi.size() != 4) in.fail("roi", "must be a sequence [x, y, w, h]");
  for (int i = 0; i < 4; ++i) {
    if (!roi[i].isInt()) in.fail("roi", "must hold four integers");
  }
  m.roi = cv::Rect(static_cast<int>(roi[0]), static_cast<int>(roi[1]), static_cast<int>(roi[2]),
                   static_cast<int>(roi[3]));
  m.threshold = in.real(root, "", "threshold", 0.0, 1.0);
  m.threshold_method = in.string(root, "threshold_method");
  if (m.threshold_method != "automatic" && m.threshold_method != "manual") {
    in.fail("threshold_method", "must be \"automatic\" or \"manual\"");
  }
  const cv::FileNode rfch = in.require(root, "", "rfch");
  if (!rfch.isMap()) in.fail("rfch", "must be a map");
  RfchModel& r = m.rfch;
  r.fields.normalized_colour = in.integer(rfch, "rfch.", "normalized_colour", 0, 1) != 0;
  r.fields.intensity = in.integer(rfch, "rfch.", "intensity", 0, 1) != 0;
  r.fields.gradient_magnitude = in.integer(rfch, "rfch.", "gradient_magnitude", 0, 1) != 0;
  r.fields.laplacian = in.integer(rfch, "rfch.", "laplacian", 0, 1) != 0;
  const cv::FileNode scales = in.require(rfch, "rfch.", "scales_px");
  if (!scales.isSeq() || scales.size() == 0 || scales.size() > 4) {
    in.fail("rfch.scales_px", "must be a sequence of 1 to 4 numbers");
  }
  r.fields.scales_px.clear();
  for (size_t i = 0; i < scales.size(); ++i) {
    if (!scales[static_cast<int>(i)].isReal() && !scales[static_cast<int>(i)].isInt()) {
      in.fail("rfch.scales_px", "must hold numbers");
    }
    r.fields.scales_px.push_back(static_cast<double>(scales[static_cast<int>(i)]));
  }
  r.fields.derivative_weight = in.real(rfch, "rfch.", "derivative_weight", 0.0, 100.0);
  // Absent in entries written before it: intensity at full weight.
  r.fields.intensity_weight = rfch["intensity_weight"].empty()
                                  ? 1.0
                                  : in.real(rfch, "rfch.", "intensity_weight", 0.0, 100.0);
  r.radius_px = in.integer(rfch, "rfch.", "radius_px", 1, 64);
  // Absent in entries written before the lattice existed: they labelled every pixel.
  r.label_stride = rfch["label_stride_px"].empty()
                       ? 1
                       : in.integer(rfch, "rfch.", "label_stride_px", 1, std::min(8, r.radius_px));
  r.normalize_by_smaller_mass = in.integer(rfch, "rfch.", "normalize_by_smaller_mass", 0, 1) != 0;
  // Absent in entries written before it: none.
  r.scale_mass_tolerance = rfch["scale_mass_tolerance"].empty()
                               ? 0.0
                               : in.real(rfch, "rfch.", "scale_mass_tolerance", 0.0, 1000.0);
  if (r.scale_mass_tolerance > 0.0 && r.scale_mass_tolerance < 1.0) {
    in.fail("rfch.scale_mass_tolerance", "must be 0 (none) or at least 1");
  }
  // Absent in entries written before it: none, so they vote as their thresholds were learned.
  r.frame_background_weight = rfch["frame_background_weight"].empty()
                                  ? 0.0
                                  : in.real(rfch, "rfch.", "frame_background_weight", 0.0, 1000.0);
  r.rejection_distance = static_cast<float>(in.real(rfch, "rfch.", "rejection_distance", 0.0, 1e6));
  r.centres = in.matrix(rfch, "rfch.", "centres", CV_32F);
  const int d = descriptor_length(r.fields);
  if (r.centres.cols != d) {
    in.fail("rfch.centres", "has " + std::to_string(r.centres.cols) +
                                " columns, the receptive fields give " + std::to_string(d));
  }
  if (r.centres.rows < 2 || r.centres.rows > 255) in.fail("rfch.centres", "needs 2 to 255 rows");
  const cv::Mat hist = in.matrix(rfch, "rfch.", "histogram", CV_64F);
  if (static_cast<int>(hist.total()) != tri_size(r.centres.rows)) {
    in.fail("rfch.histogram", "has " + std::to_string(hist.total()) + " bins, expected " +
                                  std::to_string(tri_size(r.centres.rows)));
  }
  r.histogram.assign(hist.ptr<double>(), hist.ptr<double>() + hist.total());
  for (double v : r.histogram) {
    if (!(v >= 0.0) || !std::isfinite(v)) in.fail("rfch.histogram", "holds a negative value");
  }
  // Absent in entries of one histogram (averaged over the training scales).
  if (!rfch["scale_histograms"].empty()) {
    const cv::Mat scales = in.matrix(rfch, "rfch.", "scale_histograms", CV_64F);
    if (scales.cols != hist.cols * hist.rows || scales.rows < 1 || scales.rows > 8) {
      in.fail("rfch.scale_histograms",
              "needs 1 to 8 rows of " + std::to_string(hist.total()) + " bins");
    }
    r.scale_histograms = from_rows(scales);
    for (double v : cv::Mat_<double>(scales)) {
      if (!(v >= 0.0) || !std::isfinite(v))
        in.fail("rfch.scale_histograms", "holds a negative value");
    }
  }
  // Absent in entries without background weights.
  if (!rfch["bin_weights"].empty()) {
    const cv::Mat weights = in.matrix(rfch, "rfch.", "bin_weights", CV_64F);
    const int rows = static_cast<int>(r.scale_histograms.size()) + 1;
    if (weights.cols != static_cast<int>(hist.total()) || weights.rows != rows) {
      in.fail("rfch.bin_weights", "needs " + std::to_string(rows) + " rows of " +
                                      std::to_string(hist.total()) + " bins");
    }
    r.bin_weights = from_rows(weights);
    for (double v : cv::Mat_<double>(weights)) {
      if (!(v >= 0.0 && v <= 1.0)) in.fail("rfch.bin_weights", "holds a value outside [0, 1]");
    }
  }
  const cv::FileNode sift = in.require(root, "", "sift");
  if (!sift.isMap()) in.fail("sift", "must be a map");
  try {
    cv::read(in.require(sift, "sift.", "keypoints"), m.sift.keypoints);
  } catch (const cv::Exception&) {
    in.fail("sift.keypoints", "is not a key point list");
  }
  m.sift.descriptors = in.matrix(sift, "sift.", "descriptors", CV_32F);
  if (m.sift.descriptors.rows != static_cast<int>(m.sift.keypoints.size()) ||
      m.sift.descriptors.cols != 128) {
    in.fail("sift.descriptors", "must have one 128-wide row per key point");
  }
  const auto png = path.parent_path() / (m.name + ".png");
  m.training_image = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  if (m.training_image.empty())
    throw DatabaseError(file + ": training image " + png.string() + " is missing or unreadable");
  if ((m.roi & cv::Rect(0, 0, m.training_image.cols, m.training_image.rows)) != m.roi ||
      m.roi.area() <= 0) {
    in.fail("roi", "is not inside the training image");
  }
  return m;
}

ObjectDatabase ObjectDatabase::load(const std::filesystem::path& dir) {
  const std::string index = (dir / "objects.yaml").string();
  cv::FileStorage fs;
  try {
    if (!fs.open(index, cv::FileStorage::READ)) throw DatabaseError(index + ": cannot open");
  } catch (const cv::Exception& e) {
    throw DatabaseError(index + ": not a valid YAML index (" + e.err + ")");
  }
  const EntryReader in(index);
  if (in.string(fs.root(), "format") != "lookout-object-database") {
    in.fail("format", "must be \"lookout-object-database\"");
  }
  in.integer(fs.root(), "", "version", 1, 1);
  const cv::FileNode objects = in.require(fs.root(), "", "objects");
  if (!objects.isSeq()) in.fail("objects", "must be a sequence of names");
  ObjectDatabase db;
  for (const auto& node : objects) {
    if (!node.isString()) in.fail("objects", "must hold strings");
    const std::string name = static_cast<std::string>(node);
    if (!valid_name(name)) in.fail("objects", "holds the invalid name '" + name + "'");
    ObjectModel m = load_entry(dir / (name + ".yaml"));
    if (m.name != name) {
      throw DatabaseError((dir / (name + ".yaml")).string() + ": key 'name' is '" + m.name +
                          "', the index says '" + name + "'");
    }
    db.add(std::move(m));
  }
  return db;
}

}  // namespace lookout::vision
