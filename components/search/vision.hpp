// Vision: the three-step visual search of one view at a time (paper section 3), driving the
// camera itself: for each zoom window it commands pan, tilt and zoom, waits until the camera
// reports the command settled, and uses only the frame taken after that.
//
//   subscribes  vision/look           lookout_msgs/LookRequest      default
//               camera/image_raw      sensor_msgs/Image (zero-copy)  sensor_data
//               camera/frame_info     lookout_msgs/CameraFrameInfo   default
//               camera/camera_info    sensor_msgs/CameraInfo         sensor_data
//               ptz/state             lookout_msgs/PtzState          default: the clock that
//                                     counted the modeled processing (send_command)
//   publishes   ptz/command           lookout_msgs/PtzCommand        default
//               vision/result         lookout_msgs/LookResult        default
//               search/detections     lookout_msgs/Detections        sensor_data (dashboards)
//               sim/wait              builtin_interfaces/Duration    default: the modeled
//                                     processing time of each image (simulator only)
//
// Robot time counts image processing as the paper's does (4.5: "a couple of seconds" per
// acquired image per object sought in it): after each image, `processing_time_per_object`
// seconds per object processed in it are asked of the simulator's clock, and the view's result is
// stamped after them. 0 turns this off (a real robot's clock counts the real processing).
//
// Objects are trained at start from the photos of the objects file (vision/objects_file.hpp),
// against background photos for the automatic thresholds; `database` caches the result.
// The camera (field of view, zoom range, head limits, height) is the live one, from the camera
// info and frame info of one frame as the planner takes it (conversions.hpp camera_description);
// the image size stays the options' (the objects are trained for it). Until the first such pair
// it is the options' camera with `pan_limits_deg` and `tilt_limits_deg`.
//
// A view whose frame does not come within `view_timeout` is asked again `retries` times, then
// ends as TIMED_OUT with whatever it had found.
#pragma once

#include <map>
#include <mutex>
#include <optional>

#include "common/camera.hpp"
#include "components/runtime/logging.hpp"
#include "components/runtime/node.hpp"
#include "msg/builtin_interfaces.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/sensor_msgs.hpp"
#include "vision/object_database.hpp"
#include "vision/visual_search.hpp"

namespace lookout::search {

class Vision : public runtime::Node {
 public:
  explicit Vision(const runtime::NodeOptions& options);
  const vision::ObjectDatabase& database() const { return db_; }

 private:
  struct Active {
    lookout_msgs::msg::LookRequest request;
    std::unique_ptr<vision::VisualSearch> search;  // made with the first frame's robot pose
    vision::CameraState pending;                   // what the last command asked for
    uint32_t command_id = 0;
    std::optional<lookout_msgs::msg::CameraFrameInfo> settled_info;
    runtime::Clock::time_point sent;
    int attempts = 0;
    uint32_t images = 0;
    uint32_t zooms = 0;
    std::size_t transitions_seen = 0;
    builtin_interfaces::msg::Time last_stamp;  // of the last frame used: the robot's time
    double last_processing_s = 0.0;            // modeled processing of that frame
    bool deferred = false;  // the pending command waits for the simulator's clock (send_command)
  };

  void on_look(const lookout_msgs::msg::LookRequest& request);
  void on_frame_info(const lookout_msgs::msg::CameraFrameInfo& info);
  void on_camera_info(const sensor_msgs::msg::CameraInfo& info);
  // With the lock held: the live camera from a camera info and a frame info of one stamp.
  void describe_camera();
  // The options with the live camera.
  vision::VisionOptions camera_options() const;
  void on_image(std::shared_ptr<const sensor_msgs::msg::Image> image);
  void on_watchdog();
  // `retry`: the same request again after a timeout (not another zoom).
  void command(const vision::CameraState& state, bool retry = false);
  // Publishes the pending command. The modeled processing asked of the simulator's clock
  // (sim/wait) and the next command are two topics, which its executor may take in either
  // order: a command goes out once a PTZ state stamped after that processing shows the clock
  // has counted it, so every frame's stamp, and the robot time, are the same in every run.
  void send_command();
  void on_ptz_state(const lookout_msgs::msg::PtzState& state);
  // With the lock held: pairs a settled frame_info with its image and runs one step.
  void try_process();
  void finish(uint8_t status, const std::string& error);
  void publish_detections(const vision::Frame& frame,
                          const lookout_msgs::msg::CameraFrameInfo& info, vision::SearchStep step);
  // Asks the simulator's clock for the modeled processing of the frame just processed.
  void model_processing(std::size_t objects);
  // Debug log of one decision of the visual search, for diagnosing a missed object.
  void log_transition(const vision::Frame& frame, const vision::Transition& t);
  void train(const std::string& models, const std::vector<std::string>& backgrounds,
             const std::string& cache);

  vision::VisionOptions options_;
  vision::ObjectDatabase db_;
  double view_timeout_ = 5.0;
  CameraDescription camera_;  // the live camera (describe_camera)
  bool camera_described_ = false;
  std::optional<sensor_msgs::msg::CameraInfo> camera_info_;
  std::optional<lookout_msgs::msg::CameraFrameInfo> frame_info_;
  runtime::RateLimitedLog camera_problems_{30.0};
  int retries_ = 1;
  double processing_per_object_s_ = 2.0;
  std::mutex mutex_;
  runtime::RateLimitedLog bad_frames_{5.0};  // in-process frames that fail validation
  std::optional<Active> active_;
  // The last view's result: the manager asks a view again when a reader joins its look topic
  // (a recorder, `lookout topic echo`, a vision respawned), and a view already done is answered
  // from it rather than looked at again (more frames, more robot time, a busy vision).
  std::shared_ptr<const lookout_msgs::msg::LookResult> last_result_;
  lookout_msgs::msg::LookRequest last_request_;  // the request it answered
  uint32_t next_command_id_ = 1;
  double clock_needed_ = 0.0;  // modeled seconds: the last frame's stamp and its processing
  double clock_seen_ = 0.0;    // the latest PTZ state's stamp
  runtime::RateLimitedLog clock_problems_{30.0};
  // The last few images by stamp, so a frame_info and its image pair whatever their order.
  std::map<std::pair<int32_t, uint32_t>, std::shared_ptr<const sensor_msgs::msg::Image>> images_;

  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::PtzCommand>> ptz_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::LookResult>> result_pub_;
  std::shared_ptr<runtime::Publisher<lookout_msgs::msg::Detections>> detections_pub_;
  std::shared_ptr<runtime::Publisher<builtin_interfaces::msg::Duration>> wait_pub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::LookRequest>> look_sub_;
  std::shared_ptr<runtime::Subscription<sensor_msgs::msg::Image>> image_sub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::CameraFrameInfo>> info_sub_;
  std::shared_ptr<runtime::Subscription<sensor_msgs::msg::CameraInfo>> camera_info_sub_;
  std::shared_ptr<runtime::Subscription<lookout_msgs::msg::PtzState>> ptz_state_sub_;
  std::shared_ptr<runtime::Timer> watchdog_;
};

}  // namespace lookout::search
