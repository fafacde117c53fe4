#include "components/search/vision.hpp"

#include "components/search/conversions.hpp"
#include "idl/validation.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "components/runtime/registry.hpp"
#include "components/runtime/time.hpp"
#include "vision/objects_file.hpp"

namespace lookout::search {
namespace {

std::pair<int32_t, uint32_t> key(const builtin_interfaces::msg::Time& t) {
  return {t.sec, t.nanosec};
}

uint8_t distance_method(const vision::DistanceEstimate& d) {
  using H = lookout_msgs::msg::Hypothesis;
  if (d.method == vision::DistanceEstimate::Method::VoteMatrix) return H::DISTANCE_VOTE_MATRIX;
  return d.quality == vision::DistanceEstimate::Quality::Adequate ? H::DISTANCE_SIFT
                                                                  : H::DISTANCE_SIFT_ROUGH;
}

// Stamps carry nanoseconds, the clock's sums doubles.
constexpr double kClockTolerance = 1e-6;
// Wall seconds a command waits for the simulator's clock before it goes anyway.
constexpr double kClockWait = 1.0;

// The same view of the same search asked again (not another view that reuses its id).
bool same_look(const lookout_msgs::msg::LookRequest& a, const lookout_msgs::msg::LookRequest& b) {
  return a.request_id == b.request_id && a.view_id == b.view_id && a.node_id == b.node_id &&
         a.pan == b.pan && a.tilt == b.tilt && a.objects == b.objects;
}

}  // namespace

Vision::Vision(const runtime::NodeOptions& o) : Node(o) {
  // First, so that the parameters below default to the file's values and override them.
  const std::string options_file = declare_parameter<std::string>(
      "options", "",
      {"vision options file (YAML with vision/options.hpp's keys; the parameters below override "
       "single ones); empty: the defaults"});
  if (!options_file.empty()) {
    try {
      options_ = vision::load_vision_options(options_file);
    } catch (const std::invalid_argument& e) {
      reject_parameter("options", e.what());
    }
  }
  const std::string models = declare_parameter<std::string>(
      "objects_file", "", {"objects file: the objects (name, size, photos) the robot knows"});
  const std::string cache = declare_parameter<std::string>(
      "database", "",
      {"object database folder: loaded if it exists and was trained with these options, else "
       "(re)written"});
  const auto backgrounds = declare_parameter<std::vector<std::string>>(
      "backgrounds",
      {"/usr/share/doc/opencv-doc/examples/data/graf1.png",
       "/usr/share/doc/opencv-doc/examples/data/leuvenA.jpg",
       "/usr/share/doc/opencv-doc/examples/data/messi5.jpg",
       "/usr/share/doc/opencv-doc/examples/data/stuff.jpg"},
      {"photos without the objects, for the automatic thresholds and the RFCH background weights"});
  view_timeout_ = declare_parameter<double>("view_timeout", 5.0,
                                            {"seconds to wait for a settled frame", 0.05, 600.0});
  retries_ =
      declare_parameter<int>("retries", 1, {"times a timed-out frame is asked again", 0, 10});
  processing_per_object_s_ = declare_parameter<double>(
      "processing_time_per_object", 2.0,
      {"modeled seconds of processing per image and object sought in it (paper 4.5), added to "
       "the simulator's clock; 0: none",
       0.0, 60.0});
  const auto pan_limits = declare_parameter<std::vector<double>>(
      "pan_limits_deg", {kPaperCamera.pan_min_deg, kPaperCamera.pan_max_deg},
      {"the head's pan range, degrees, until its PTZ state gives it", -180.0, 180.0});
  const auto tilt_limits = declare_parameter<std::vector<double>>(
      "tilt_limits_deg", {kPaperCamera.tilt_min_deg, kPaperCamera.tilt_max_deg},
      {"the head's tilt range, degrees, until its PTZ state gives it", -90.0, 90.0});
  for (const auto& [key, l] :
       {std::pair{"pan_limits_deg", &pan_limits}, std::pair{"tilt_limits_deg", &tilt_limits}}) {
    if (l->size() != 2 || (*l)[0] >= (*l)[1]) reject_parameter(key, "is [min, max] with min < max");
  }
  options_.geometric_check = declare_parameter<bool>("geometric_check", options_.geometric_check,
                                                     {"verify SIFT matches with a homography"});
  options_.sift_coarse_frames =
      declare_parameter<bool>("sift_coarse_frames", options_.sift_coarse_frames,
                              {"SIFT of frames from their own resolution, the doubled frame "
                               "when they do not recognize"});
  options_.rfch.background_weight = declare_parameter<double>(
      "background_weight", options_.rfch.background_weight,
      {"RFCH pairs the backgrounds show weigh less (rfch.background_weight; 0: off)", 0.0, 1000.0});
  options_.rfch.frame_background_weight = declare_parameter<double>(
      "frame_background_weight", options_.rfch.frame_background_weight,
      {"RFCH pairs the frame is full of weigh less (rfch.frame_background_weight; 0: off)", 0.0,
       1000.0});
  options_.validate();
  // Until the camera describes itself (describe_camera): the options' camera, the limits above.
  camera_ = options_.camera();
  camera_.pan_min_deg = pan_limits[0];
  camera_.pan_max_deg = pan_limits[1];
  camera_.tilt_min_deg = tilt_limits[0];
  camera_.tilt_max_deg = tilt_limits[1];
  if (models.empty() && cache.empty()) {
    reject_parameter("objects_file", "give it or 'database'");
  }
  train(models, backgrounds, cache);

  ptz_pub_ = create_publisher<lookout_msgs::msg::PtzCommand>("ptz/command");
  result_pub_ = create_publisher<lookout_msgs::msg::LookResult>("vision/result");
  detections_pub_ =
      create_publisher<lookout_msgs::msg::Detections>("search/detections", "sensor_data");
  wait_pub_ = create_publisher<builtin_interfaces::msg::Duration>("sim/wait");
  look_sub_ = create_subscription<lookout_msgs::msg::LookRequest>(
      "vision/look", "default", [this](const lookout_msgs::msg::LookRequest& r) { on_look(r); });
  ptz_state_sub_ = create_subscription<lookout_msgs::msg::PtzState>(
      "ptz/state", "default", [this](const lookout_msgs::msg::PtzState& s) { on_ptz_state(s); });
  info_sub_ = create_subscription<lookout_msgs::msg::CameraFrameInfo>(
      "camera/frame_info", "default",
      [this](const lookout_msgs::msg::CameraFrameInfo& i) { on_frame_info(i); });
  camera_info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
      "camera/camera_info", "sensor_data",
      [this](const sensor_msgs::msg::CameraInfo& c) { on_camera_info(c); });
  runtime::SubscriptionOptions image_options;
  image_options.max_sample_bytes =
      static_cast<std::size_t>(declare_parameter<int>(
          "max_image_mib", 64,
          {"images from other processes larger than this (MiB, serialized) are refused unread, "
           "with a warning (the Cyclone configuration's MaxSampleSize, 256 MiB, bounds them all)",
           1, 256}))
      << 20;
  image_sub_ = create_subscription<sensor_msgs::msg::Image>(
      "camera/image_raw", "sensor_data",
      [this](std::shared_ptr<const sensor_msgs::msg::Image> img) { on_image(std::move(img)); },
      image_options);
  watchdog_ = create_timer(std::chrono::milliseconds(50), [this] { on_watchdog(); });
}

void Vision::train(const std::string& models, const std::vector<std::string>& backgrounds,
                   const std::string& cache) {
  std::vector<vision::KnownObject> catalogue;
  if (!models.empty()) catalogue = vision::load_objects_file(models);
  if (!cache.empty() && std::filesystem::exists(std::filesystem::path(cache) / "objects.yaml")) {
    try {
      db_ = vision::ObjectDatabase::load(cache);
    } catch (const vision::DatabaseError& e) {
      // A cache this build cannot read (one of an older format, or damaged) is trained again
      // from the objects file and overwritten; without an objects file it is all there is.
      if (catalogue.empty()) throw;
      logger().warn("the database {} cannot be loaded ({}): retraining", cache, e.what());
      db_ = {};
    }
  }
  if (db_.size() > 0) {
    std::vector<std::string> known;
    for (const auto& k : catalogue) known.push_back(k.name);
    auto cached = db_.names();
    std::sort(known.begin(), known.end());
    std::sort(cached.begin(), cached.end());
    if (!catalogue.empty() && known != cached) {
      logger().warn("the database {} holds other objects than {}: retraining", cache, models);
      db_ = {};
    }
  }
  if (db_.size() > 0) {
    // Without background images training learns no background weights.
    vision::VisionOptions expected = options_;
    if (backgrounds.empty()) expected.rfch.background_weight = 0.0;
    const auto names = db_.names();
    const auto stale = std::find_if(names.begin(), names.end(), [&](const std::string& n) {
      if (!vision::trained_with(db_.get(n), expected)) return true;
      // Trained on another number of photos than the objects file gives.
      const auto k = std::find_if(catalogue.begin(), catalogue.end(),
                                  [&](const vision::KnownObject& o) { return o.name == n; });
      return k != catalogue.end() && k->photos.size() != db_.get(n).photo_count();
    });
    if (stale == names.end()) {
      logger().info("loaded {} objects from {}", db_.size(), cache);
      return;
    }
    logger().warn(
        "the database {} was trained with other RFCH options or photos ('{}' first): retraining",
        cache, *stale);
    db_ = {};
  }
  std::vector<cv::Mat> negatives;
  for (const auto& path : backgrounds) {
    cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
    if (m.empty()) reject_parameter("backgrounds", "cannot read '" + path + "'");
    negatives.push_back(m);
  }
  std::size_t k = 0;
  for (const auto& obj : catalogue) {
    const auto t0 = std::chrono::steady_clock::now();
    vision::ObjectTrainingInput in;
    in.name = obj.name;
    // Every photo is trained (each its own RFCH model, threshold and SIFT features).
    in.image = obj.photo();
    for (std::size_t i = 1; i < obj.photos.size(); ++i) {
      in.more_photos.push_back({obj.photos[i].image, std::nullopt});
    }
    in.width_m = obj.width_m;
    in.height_m = obj.height_m;
    in.backgrounds = negatives;
    db_.add(vision::train_object(in, options_));
    const auto& m = db_.get(obj.name);
    std::string photos;
    for (std::size_t i = 0; i < m.photo_count(); ++i) {
      const auto& p = m.photo(i);
      photos += fmt::format("{}{} SIFT features, threshold {:.3f}", i == 0 ? "" : "; ",
                            p.sift.size(), p.threshold);
    }
    logger().info("trained '{}' ({}/{}) on {} photo{}: {}, {:.1f} s", obj.name, ++k,
                  catalogue.size(), m.photo_count(), m.photo_count() == 1 ? "" : "s", photos,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  if (!cache.empty()) {
    db_.save(cache);
    logger().info("saved the object database to {}", cache);
  }
}

void Vision::on_look(const lookout_msgs::msg::LookRequest& request) {
  std::lock_guard lock(mutex_);
  auto reply_failed = [&](const std::string& why) {
    lookout_msgs::msg::LookResult r;
    r.request_id = request.request_id;
    r.view_id = request.view_id;
    r.status = lookout_msgs::msg::LookResult::FAILED;
    r.error = why;
    logger().warn("view {} rejected: {}", request.view_id, why);
    result_pub_->publish(std::move(r));
  };
  // The manager asks a view again when a vision process joins (one respawned, say): the view
  // already under way goes on.
  if (active_ && active_->request.request_id == request.request_id &&
      active_->request.view_id == request.view_id) {
    return;
  }
  if (!active_ && last_result_ && same_look(last_request_, request)) {
    logger().info("view {} asked again: answering with its result", request.view_id);
    result_pub_->publish(last_result_);
    return;
  }
  if (active_)
    return reply_failed("vision is busy with view " + std::to_string(active_->request.view_id));
  for (const auto& name : request.objects) {
    if (!db_.find(name)) return reply_failed("unknown object '" + name + "'");
  }
  if (request.objects.empty()) return reply_failed("no objects to look for");
  if (!request.reach.empty() && request.reach.size() != request.objects.size()) {
    logger().warn("view {}: {} reaches for {} objects; looking without the plan's distances",
                  request.view_id, request.reach.size(), request.objects.size());
  }
  if (!std::isfinite(request.pan) || !std::isfinite(request.tilt)) {
    return reply_failed("pan and tilt must be finite");
  }
  active_.emplace();
  active_->request = request;
  command(vision::CameraState{request.pan, request.tilt, 1.0});
}

void Vision::command(const vision::CameraState& wanted, bool retry) {
  Active& a = *active_;
  // A window beyond the head's reach is looked at from as close as it goes: the frame then
  // reports where the camera really pointed, and the search uses that.
  vision::CameraState state = wanted;
  state.pan_rad = std::clamp(state.pan_rad, camera_.pan_min_rad(), camera_.pan_max_rad());
  state.tilt_rad = std::clamp(state.tilt_rad, camera_.tilt_min_rad(), camera_.tilt_max_rad());
  a.pending = state;
  a.command_id = next_command_id_++;
  a.settled_info.reset();
  a.sent = runtime::Clock::now();
  if (!retry && state.zoom > 1.0 + 1e-9) ++a.zooms;
  a.deferred = clock_seen_ + kClockTolerance < clock_needed_;
  if (!a.deferred) send_command();
}

void Vision::send_command() {
  Active& a = *active_;
  a.deferred = false;
  lookout_msgs::msg::PtzCommand c;
  c.command_id = a.command_id;
  c.pan = a.pending.pan_rad;
  c.tilt = a.pending.tilt_rad;
  c.zoom = a.pending.zoom;
  ptz_pub_->publish(std::move(c));
}

void Vision::on_ptz_state(const lookout_msgs::msg::PtzState& state) {
  std::lock_guard lock(mutex_);
  clock_seen_ = std::max(clock_seen_, runtime::to_seconds(state.header.stamp));
  if (active_ && active_->deferred && clock_seen_ + kClockTolerance >= clock_needed_) {
    send_command();
  }
}

void Vision::on_camera_info(const sensor_msgs::msg::CameraInfo& c) {
  std::lock_guard lock(mutex_);
  camera_info_ = c;
  describe_camera();
}

void Vision::describe_camera() {
  // The camera info and the frame info of one frame share its stamp (as the planner takes them).
  if (!camera_info_ || !frame_info_ ||
      key(camera_info_->header.stamp) != key(frame_info_->header.stamp)) {
    return;
  }
  try {
    CameraDescription live = camera_description(*camera_info_, *frame_info_);
    if (live.width_px != options_.image_width_px || live.height_px != options_.image_height_px) {
      camera_problems_.warn(
          logger(), "the camera's images are {}x{}, the objects were trained for {}x{}",
          live.width_px, live.height_px, options_.image_width_px, options_.image_height_px);
    }
    // The database was trained for the options' image size: frames of another are refused.
    live.width_px = options_.image_width_px;
    live.height_px = options_.image_height_px;
    if (!camera_described_) {
      logger().info(
          "camera: {:.1f} deg wide at 1x, {:.2f} m high, zoom {:.0f}x to {:.0f}x, pan {:.0f} to "
          "{:.0f} deg, tilt {:.0f} to {:.0f} deg",
          live.hfov_deg, live.mount_height_m, live.zoom_min, live.zoom_max, live.pan_min_deg,
          live.pan_max_deg, live.tilt_min_deg, live.tilt_max_deg);
      camera_described_ = true;
    }
    camera_ = live;
  } catch (const std::invalid_argument& e) {
    camera_problems_.warn(logger(), "{}; keeping the camera as it was", e.what());
  }
  camera_info_.reset();
  frame_info_.reset();
}

vision::VisionOptions Vision::camera_options() const {
  vision::VisionOptions o = options_;
  o.set_camera(camera_);
  return o;
}

void Vision::on_frame_info(const lookout_msgs::msg::CameraFrameInfo& info) {
  std::lock_guard lock(mutex_);
  frame_info_ = info;
  describe_camera();
  if (!active_ || info.ptz.command_id != active_->command_id || !info.ptz.settled) return;
  if (!active_->settled_info) active_->settled_info = info;
  try_process();
}

void Vision::on_image(std::shared_ptr<const sensor_msgs::msg::Image> image) {
  std::lock_guard lock(mutex_);
  // Frames from this process skip the runtime's check of remote samples: check them the same
  // way, so a bad one never reaches the image wrapped below.
  if (const std::string problem = idl::validate(*image); !problem.empty()) {
    bad_frames_.warn(logger(), "dropped a frame: {}", problem);
    return;
  }
  images_[key(image->header.stamp)] = std::move(image);
  while (images_.size() > 8) images_.erase(images_.begin());
  try_process();
}

void Vision::try_process() {
  if (!active_ || !active_->settled_info) return;
  Active& a = *active_;
  const auto info = *a.settled_info;
  auto it = images_.find(key(info.header.stamp));
  if (it == images_.end()) return;
  const auto image = it->second;
  vision::Frame frame;
  try {
    frame.image = to_bgr(*image);  // bgr8: the subscription's buffer, wrapped without a copy
  } catch (const std::invalid_argument& e) {
    finish(lookout_msgs::msg::LookResult::FAILED, e.what());
    return;
  }
  frame.camera = vision::CameraState{info.ptz.pan, info.ptz.tilt, info.ptz.zoom};
  a.settled_info.reset();
  a.last_stamp = info.header.stamp;
  ++a.images;
  try {
    if (!a.search) {
      const vision::RobotPose robot{info.base_pose.x, info.base_pose.y, info.base_pose.theta};
      vision::CameraMount mount;
      mount.position_m.z() = info.camera_height > 0 ? info.camera_height : camera_.mount_height_m;
      a.search = std::make_unique<vision::VisualSearch>(
          db_, a.request.objects, vision::CameraState{a.request.pan, a.request.tilt, 1.0}, robot,
          camera_options(), mount,
          a.request.reach.size() == a.request.objects.size() ? a.request.reach
                                                             : std::vector<double>{});
    }
    const auto request = a.search->next_request();
    const auto step = request ? request->step : vision::SearchStep::Initial;
    const std::size_t objects = request ? request->objects.size() : 0;
    a.search->process(frame);
    publish_detections(frame, info, step);
    model_processing(objects);
  } catch (const std::exception& e) {
    finish(lookout_msgs::msg::LookResult::FAILED, std::string("visual search failed: ") + e.what());
    return;
  }
  if (auto next = a.search->next_request()) {
    a.attempts = 0;
    command(next->camera);
  } else {
    finish(lookout_msgs::msg::LookResult::COMPLETED, "");
  }
}

void Vision::model_processing(std::size_t objects) {
  Active& a = *active_;
  a.last_processing_s = processing_per_object_s_ * static_cast<double>(objects);
  if (a.last_processing_s <= 0.0) return;
  clock_needed_ = runtime::to_seconds(a.last_stamp) + a.last_processing_s;
  wait_pub_->publish(runtime::to_stamp<builtin_interfaces::msg::Duration>(a.last_processing_s));
}

void Vision::log_transition(const vision::Frame& frame, const vision::Transition& t) {
  if (!logger().should_log(spdlog::level::debug)) return;
  std::string what = fmt::format(
      "view {} frame {} ({}, pan {:.1f} tilt {:.1f} deg, zoom {:.2f}): "
      "'{}' {}",
      active_->request.view_id, active_->images, to_string(t.step),
      frame.camera.pan_rad * 180 / std::numbers::pi, frame.camera.tilt_rad * 180 / std::numbers::pi,
      frame.camera.zoom, t.object, to_string(t.decision));
  if (t.distance) {
    what += fmt::format(
        ", {:.2f} m by {}", t.distance->distance_m,
        t.distance->method == vision::DistanceEstimate::Method::Sift ? "SIFT" : "vote matrix");
  }
  if (t.final_zoom > 0) what += fmt::format(", final zoom {:.2f}", t.final_zoom);
  if (t.recognition) {
    what += fmt::format(", sanity {:.3f}, {} of {} SIFT matches", t.recognition->sanity_similarity,
                        t.recognition->matches, t.recognition->training_features);
  }
  logger().debug("{}", what);
}

void Vision::publish_detections(const vision::Frame& frame,
                                const lookout_msgs::msg::CameraFrameInfo& info,
                                vision::SearchStep step) {
  Active& a = *active_;
  auto d = std::make_unique<lookout_msgs::msg::Detections>();
  d->header = info.header;
  d->request_id = a.request.request_id;
  d->view_id = a.request.view_id;
  d->step = static_cast<uint8_t>(step);
  d->pan = frame.camera.pan_rad;
  d->tilt = frame.camera.tilt_rad;
  d->zoom = frame.camera.zoom;
  const auto& transitions = a.search->transitions();
  for (std::size_t i = a.transitions_seen; i < transitions.size(); ++i) {
    const auto& t = transitions[i];
    log_transition(frame, t);
    // Why each candidate was accepted or refused: the library returns it, the component logs it.
    if (t.recognition) {
      // A recognition held for a confirming frame, or dropped by it, says so where it is logged.
      const char* held = t.decision == vision::Decision::ToConfirm     ? ", to be confirmed"
                         : t.decision == vision::Decision::Unconfirmed ? ", not confirmed"
                                                                       : "";
      if (t.recognition->found || *held != '\0') {
        logger().info("view {} frame {} (zoom {:.2f}): '{}' {}{}", a.request.view_id, a.images,
                      frame.camera.zoom, t.object, vision::describe(*t.recognition), held);
      } else {
        logger().debug("view {} frame {} (zoom {:.2f}): '{}' {}", a.request.view_id, a.images,
                       frame.camera.zoom, t.object, vision::describe(*t.recognition));
      }
    }
    if (!t.distance) continue;
    lookout_msgs::msg::Hypothesis h;
    h.object = t.object;
    const cv::Rect& b = t.distance->bounding_box_px;
    h.x = static_cast<uint32_t>(std::max(0, b.x));
    h.y = static_cast<uint32_t>(std::max(0, b.y));
    h.width = static_cast<uint32_t>(std::max(0, b.width));
    h.height = static_cast<uint32_t>(std::max(0, b.height));
    h.distance = static_cast<float>(t.distance->distance_m);
    h.distance_method = distance_method(*t.distance);
    d->hypotheses.push_back(std::move(h));
  }
  a.transitions_seen = transitions.size();
  // The windows still to visit, drawn where they lie in this frame.
  if (auto next = a.search->next_request()) {
    const vision::CameraModel model(camera_);
    const double f = model.focal_px(frame.camera.zoom);
    lookout_msgs::msg::ZoomWindow w;
    w.objects = next->objects;
    w.magnification = next->camera.zoom;
    const double cx =
        model.width_px() / 2.0 - f * std::tan(next->camera.pan_rad - frame.camera.pan_rad);
    const double cy =
        model.height_px() / 2.0 - f * std::tan(next->camera.tilt_rad - frame.camera.tilt_rad);
    const double scale = frame.camera.zoom / std::max(1e-9, next->camera.zoom);
    w.width = static_cast<uint32_t>(model.width_px() * scale);
    w.height = static_cast<uint32_t>(model.height_px() * scale);
    w.x = static_cast<uint32_t>(std::max(0.0, cx - w.width / 2.0));
    w.y = static_cast<uint32_t>(std::max(0.0, cy - w.height / 2.0));
    d->zoom_windows.push_back(std::move(w));
  }
  detections_pub_->publish(std::move(d));
}

void Vision::finish(uint8_t status, const std::string& error) {
  Active& a = *active_;
  auto r = std::make_unique<lookout_msgs::msg::LookResult>();
  r->request_id = a.request.request_id;
  r->view_id = a.request.view_id;
  r->status = status;
  r->error = error;
  // The robot time when the view ends: after the last frame and its processing.
  r->header.stamp = runtime::to_stamp(runtime::to_seconds(a.last_stamp) + a.last_processing_s);
  r->images = a.images;
  r->zooms = a.zooms;
  if (a.search) {
    for (const auto& f : a.search->found()) {
      lookout_msgs::msg::ObjectFound m;
      m.header.frame_id = "map";
      m.request_id = a.request.request_id;
      m.object = f.name;
      m.position.x = f.position_m.x();
      m.position.y = f.position_m.y();
      m.position.z = f.position_m.z();
      m.distance = f.distance.distance_m;
      m.distance_method = distance_method(f.distance);
      m.matched_features = static_cast<uint32_t>(f.recognition.matches);
      m.training_features = static_cast<uint32_t>(f.recognition.training_features);
      m.pan = f.camera.pan_rad;
      m.tilt = f.camera.tilt_rad;
      m.zoom = f.camera.zoom;
      m.header.stamp = a.last_stamp;
      m.node_id = a.request.node_id;
      m.view_id = a.request.view_id;
      r->found.push_back(std::move(m));
    }
  }
  if (!error.empty()) logger().warn("view {}: {}", a.request.view_id, error);
  last_request_ = a.request;
  active_.reset();
  last_result_ = std::move(r);
  result_pub_->publish(last_result_);
}

void Vision::on_watchdog() {
  std::lock_guard lock(mutex_);
  if (!active_) return;
  const double waited =
      std::chrono::duration<double>(runtime::Clock::now() - active_->sent).count();
  // No PTZ state shows the processing counted (no simulator, or its clock started again).
  if (active_->deferred && waited >= kClockWait) {
    clock_problems_.warn(logger(),
                         "no PTZ state stamped after {:.3f} s (the modeled processing) within "
                         "{:.0f} s: commanding the camera anyway",
                         clock_needed_, kClockWait);
    send_command();
    return;
  }
  if (waited < view_timeout_) return;
  if (active_->attempts < retries_) {
    ++active_->attempts;
    logger().warn("view {}: no settled frame after {:.1f} s, asking again",
                  active_->request.view_id, waited);
    command(active_->pending, true);
    return;
  }
  finish(lookout_msgs::msg::LookResult::TIMED_OUT,
         "no settled frame from the camera after " + std::to_string(retries_ + 1) + " attempts");
}

}  // namespace lookout::search

LOOKOUT_REGISTER_COMPONENT(lookout::search::Vision, "lookout::search::Vision",
                           "three-step visual search of one view: RFCH, zoom windows, SIFT")
