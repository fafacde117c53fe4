// The object database: per object its name and real size, and per training photo (one or more:
// views, scales) its image and region of interest, RFCH model, detection threshold and SIFT
// features; trained from photos and saved to and loaded from a directory.
//
// On-disk format (YAML, version 3; written with yaml-cpp, read with common::YamlReader), in
// directory DIR:
//   DIR/objects.yaml      format: "lookout-object-database", version: 3, objects: [names]
//   DIR/<name>.yaml       one entry per object:
//     name (string), width_m, height_m (real, > 0), roi: [x, y, w, h] in the training image,
//     threshold (real in [0, 1]), threshold_method ("automatic" | "manual"),
//     rfch: { normalized_colour, intensity, gradient_magnitude, laplacian (int 0/1),
//             scales_px (list of 1 to 4 reals), intensity_weight (real, optional, 1 when absent),
//             derivative_weight (real), radius_px (int),
//             label_stride_px (int, optional, 1 when absent), normalize_by_smaller_mass (int 0/1),
//             scale_mass_tolerance (real, optional, 0 = none when absent),
//             frame_background_weight (real, optional, 0 = none when absent),
//             training_gains (list of 1 to 4 reals in [0.3, 2], optional, [1] when absent),
//             rejection_distance (real), centres (K x D f32 matrix),
//             histogram (1 x K(K+1)/2 f64 matrix, training pairs per lattice pixel),
//             scale_histograms (optional, S x K(K+1)/2 f64: the other training scales'
//             densities with rfch.best_training_scale),
//             bin_weights (optional, (S+1) x K(K+1)/2 f64 in [0, 1]: the background weights of
//             histogram, then of each scale histogram, with rfch.background_weight) },
//     sift: { keypoints (N x 7 f64 matrix, a row [x, y, size, angle, response, octave, class_id]
//             per key point), descriptors (N x 128 f32 matrix, one row per key point; u8 when
//             every value is a whole number in [0, 255], as SIFT's are) },
//     more_photos (optional, absent with one photo: every file written before several photos
//             were trained loads as a one-photo object): a list of 1 to 15 maps
//             {roi, threshold, threshold_method, rfch, sift}, each as above, for the object's
//             second, third, ... training photo
//   A matrix is {rows: R, cols: C, type: f32 | f64 | u8, data: !!binary BASE64}: its R x C
//   values, row-major, as little-endian IEEE 754 floats (f32) or doubles (f64), or bytes (u8),
//   base64-encoded (RFC 4648, '=' padded; YAML white space in it is ignored), at most 2^24
//   elements, every value finite.
//   DIR/<name>.png        the (first) training image (the region of interest is within it)
//   DIR/<name>.<i>.png    the training image of more_photos[i - 1], i = 1, 2, ...
// Loading checks every key (unknown ones too), shape, count and range, refuses YAML anchors and
// aliases and files over 32 MiB, checks a matrix's data is base64 of exactly rows x cols values
// before it is allocated, and throws DatabaseError "FILE:LINE: KEY: MESSAGE". Versions 1 (written
// with OpenCV's cv::FileStorage) and 2 (matrices as lists of numbers) are refused with a
// DatabaseError that asks to retrain.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/options.hpp"
#include "vision/rfch.hpp"
#include "vision/sift.hpp"

namespace lookout::vision {

class DatabaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What vision learns from one training photo of an object. Each photo's region shows the
// object's width x height face, so each has its own size-to-pixel relation (its region's size).
struct PhotoModel {
  cv::Mat training_image;  // as trained (scaled to fit the camera image, see VisionOptions)
  cv::Rect roi;            // the object in training_image
  RfchModel rfch;
  double threshold = 0.0;
  std::string threshold_method = "automatic";
  SiftFeatures sift;  // of the region of interest, in training-image coordinates
  cv::Size training_size_px() const { return roi.size(); }
};

// An object: its name and size, and its training photos. The object is its first photo's model
// (so code that knows one photo reads model.rfch, model.sift, ...); more_photos holds the
// others, in the objects file's order.
struct ObjectModel : PhotoModel {
  std::string name;
  double width_m = 0.0;
  double height_m = 0.0;
  std::vector<PhotoModel> more_photos;
  size_t photo_count() const { return more_photos.size() + 1; }
  const PhotoModel& photo(size_t i) const { return i == 0 ? *this : more_photos.at(i - 1); }
};

// The most training photos an object may have (the database refuses more).
inline constexpr size_t kMaxPhotosPerObject = 16;

struct TrainingPhoto {
  cv::Mat image;
  std::optional<cv::Rect> roi;  // whole image when absent
};

struct ObjectTrainingInput {
  std::string name;                        // letters, digits, '_' and '-'
  cv::Mat image;                           // the first photo
  std::optional<cv::Rect> roi;             // whole image when absent
  std::vector<TrainingPhoto> more_photos;  // the object's other photos, each trained alike
  double width_m = 0.0;
  double height_m = 0.0;
  std::vector<cv::Mat> backgrounds;        // negatives for the automatic threshold
  std::optional<double> manual_threshold;  // overrides the automatic one, for every photo
};

// Trains every photo (each its own RFCH model, automatic threshold and SIFT features). Throws
// std::invalid_argument on bad input (empty image, ROI outside, non-positive size, a training
// region with no SIFT features, more than kMaxPhotosPerObject photos).
ObjectModel train_object(const ObjectTrainingInput& input, const VisionOptions& options);

// Whether `model`'s RFCH model has what these options train: the same receptive fields, label
// stride, radius, clusters, mass rules and training-scale count, and background weights exactly
// when the options ask for them (the weight's value itself is not stored), for every photo. A
// database cached under older defaults fails this and is retrained.
bool trained_with(const ObjectModel& model, const VisionOptions& options);

class ObjectDatabase {
 public:
  void add(ObjectModel model);                            // replaces an object of the same name
  const ObjectModel& get(const std::string& name) const;  // throws std::out_of_range
  const ObjectModel* find(const std::string& name) const;
  std::vector<std::string> names() const;
  size_t size() const { return objects_.size(); }

  void save(const std::filesystem::path& dir) const;
  static ObjectDatabase load(const std::filesystem::path& dir);
  static ObjectModel load_entry(const std::filesystem::path& file);

 private:
  std::vector<ObjectModel> objects_;
};

}  // namespace lookout::vision
