#include "vision/visual_search.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

#include "vision/rfch.hpp"
#include "vision/zoom_windows.hpp"

namespace lookout::vision {

const char* to_string(SearchStep step) {
  switch (step) {
    case SearchStep::Initial:
      return "initial";
    case SearchStep::Middle:
      return "middle";
    case SearchStep::Final:
      return "final";
  }
  return "?";
}

const char* to_string(Decision d) {
  switch (d) {
    case Decision::NoHypothesis:
      return "no_hypothesis";
    case Decision::RecognizeNow:
      return "recognize_now";
    case Decision::ToMiddle:
      return "to_middle";
    case Decision::ShortcutToFinal:
      return "shortcut_to_final";
    case Decision::RepeatMiddle:
      return "repeat_middle";
    case Decision::ToFinal:
      return "to_final";
    case Decision::SanityFailed:
      return "sanity_failed";
    case Decision::NotRecognized:
      return "not_recognized";
    case Decision::Recognized:
      return "recognized";
    case Decision::ToConfirm:
      return "to_confirm";
    case Decision::Unconfirmed:
      return "unconfirmed";
    case Decision::BeyondReach:
      return "beyond_reach";
  }
  return "?";
}

VisualSearch::VisualSearch(const ObjectDatabase& database, std::vector<std::string> objects,
                           const CameraState& view, const RobotPose& robot, VisionOptions options,
                           CameraMount mount, std::vector<double> reach)
    : db_(database),
      options_(std::move(options)),
      camera_model_(options_),
      robot_(robot),
      mount_(std::move(mount)) {
  options_.validate();
  Task first;
  first.request.camera = view;
  first.request.camera.zoom = camera_model_.clamp_zoom(view.zoom);
  first.request.step = SearchStep::Initial;
  if (!reach.empty() && reach.size() != objects.size())
    throw std::invalid_argument("visual search: " + std::to_string(reach.size()) + " reaches for " +
                                std::to_string(objects.size()) + " objects");
  for (std::size_t k = 0; k < objects.size(); ++k) {
    db_.get(objects[k]);  // throws when unknown
    const double r = reach.empty() || !std::isfinite(reach[k]) ? 0.0 : std::max(reach[k], 0.0);
    first.objects.push_back({objects[k], std::nullopt, std::nullopt, r});
  }
  if (!first.objects.empty()) push_request(std::move(first));
}

std::vector<FoundObject>::iterator VisualSearch::found_entry(const std::string& name) {
  return std::find_if(found_.begin(), found_.end(),
                      [&](const FoundObject& f) { return f.name == name; });
}

void VisualSearch::push_request(Task task) {
  task.request.id = next_id_++;
  task.request.objects.clear();
  for (const auto& o : task.objects) task.request.objects.push_back(o.name);
  queue_.push_back(std::move(task));
}

std::optional<CameraRequest> VisualSearch::next_request() const {
  if (queue_.empty()) return std::nullopt;
  return queue_.front().request;
}

void VisualSearch::recognize_in(const Task& task, const PendingObject& object, const Frame& frame,
                                const std::optional<DistanceEstimate>& estimate, double final_zoom,
                                const FrameSift& features) {
  const ObjectModel& model = db_.get(object.name);
  // The outline's size is checked against the estimate that led to this frame.
  std::optional<double> expected;
  if (estimate) {
    expected = estimate->distance_m;
  } else if (object.previous) {
    expected = object.previous->distance_m;
  }
  Recognition rec = recognize(frame.image, frame.camera.zoom, model, camera_model_, options_,
                              &features(false), false, frame.camera.tilt_rad, expected);
  if (rec.sanity_passed && !rec.found && options_.sift_coarse_frames) {
    // The finest keys are only in the doubled frame: an object they alone recognize.
    rec = recognize(frame.image, frame.camera.zoom, model, camera_model_, options_, &features(true),
                    false, frame.camera.tilt_rad, expected);
  }
  Transition t{task.request.id,   task.request.step, object.name, Decision::Recognized,
               frame.camera.zoom, final_zoom,        estimate,    std::nullopt};
  if (!rec.sanity_passed) {
    t.decision = Decision::SanityFailed;
  } else if (!rec.found) {
    t.decision = Decision::NotRecognized;
  }
  t.recognition = rec;
  // A frame zoomed far past the zoom that fits the object shows only a part of it: the final
  // step's frame once more, at `camera` (that zoom), unless this frame is already one.
  auto retake = [&](double fit_zoom, const CameraState& camera,
                    const std::optional<DistanceEstimate>& d) -> std::optional<Task> {
    if (task.retake || !(fit_zoom > 0.0) ||
        frame.camera.zoom <= options_.retake_zoom_factor * fit_zoom) {
      return std::nullopt;
    }
    Task r;
    r.retake = true;
    r.request.camera = camera;
    r.request.step = SearchStep::Final;
    r.objects.push_back({object.name, d, std::nullopt});
    return r;
  };
  if (!rec.found) {
    if (object.unconfirmed) t.decision = Decision::Unconfirmed;  // not seen again: not reported
    transitions_.push_back(t);
    if (object.unconfirmed) return;
    if (rec.reason == RecognitionReason::ScaleInconsistent && rec.outline_distance_m &&
        !task.retake) {
      // A plane of the object's matches at a distance the estimate did not expect: the estimate
      // may be the wrong one (office_room's rice at 2.5 m was estimated more than 3x too close).
      // Looked at once more at the zoom that fits the outline's distance, where the object, if it
      // is one, is recognized again with that distance to check against.
      DistanceEstimate outline;
      outline.method = DistanceEstimate::Method::Sift;
      outline.quality = DistanceEstimate::Quality::Rough;
      outline.distance_m = *rec.outline_distance_m;
      outline.matches = rec.inliers;
      const double fit_zoom =
          required_magnification(outline.distance_m, model.width_m, model.height_m,
                                 model.photo(static_cast<size_t>(rec.photo)).training_size_px(),
                                 camera_model_)
              .magnification;
      Task r;
      r.retake = true;
      r.request.camera = point_camera_at(frame.camera, rec.image_point, fit_zoom, camera_model_);
      r.request.step = SearchStep::Final;
      r.objects.push_back({object.name, outline, std::nullopt});
      push_request(std::move(r));
      return;
    }
    // Too little of the object for SIFT, perhaps: taken at Eq. 1's zoom.
    CameraState at_final = frame.camera;
    at_final.zoom = camera_model_.clamp_zoom(final_zoom);
    if (auto r = retake(final_zoom, at_final, estimate)) push_request(std::move(*r));
    return;
  }
  // The most reliable distance: SIFT on this frame, else the vote matrix estimate, else the one
  // that led here.
  std::optional<DistanceEstimate> d = rec.distance;
  if (!d) d = estimate;
  if (!d) d = object.previous;
  // The photo the object was recognized on.
  const PhotoModel& photo = model.photo(static_cast<size_t>(rec.photo));
  if (!d) {
    const VoteMatrix vm = compute_vote_matrix(frame.image, photo.rfch, options_);
    // Only the strongest hypothesis is wanted, and every rule of object_hypotheses keeps it.
    const auto hyps = find_hypotheses(vm, photo.threshold);
    if (!hyps.empty()) {
      d = estimate_distance_from_votes(vm, hyps.front(), photo.threshold, model.width_m,
                                       model.height_m, camera_model_.hfov_rad(frame.camera.zoom),
                                       options_);
    }
  }
  t.distance = d;
  if (!d) {
    transitions_.push_back(t);
    return;  // recognized but not localizable: reported as not found
  }
  FoundObject f;
  f.name = object.name;
  f.distance = *d;
  f.image_point = rec.image_point;
  f.camera = frame.camera;
  f.position_m =
      localize_object(robot_, mount_, frame.camera, rec.image_point, d->distance_m, camera_model_);
  if (options_.floor_max_bottom_m > 0.0) {
    if (auto on_floor =
            rest_on_floor(camera_position(robot_, mount_), f.position_m, model.height_m,
                          options_.floor_max_bottom_m, options_.floor_max_distance_change)) {
      f.position_m = *on_floor;
    }
  }
  // Adequate: a SIFT distance from sift_distance_min_inliers inliers (with the geometric check)
  // or from sift_adequate_matches matches (without it).
  const bool adequate =
      rec.distance && rec.distance->quality == DistanceEstimate::Quality::Adequate;
  f.recognition = std::move(rec);
  const double fit_zoom = required_magnification(d->distance_m, model.width_m, model.height_m,
                                                 photo.training_size_px(), camera_model_)
                              .magnification;
  if (options_.confirm_rough_recognitions && !adequate) {
    // A handful of inliers fit a chance plane too (test seeds: 4 of 26 such reports more than
    // 0.3 m off, one 1.8 m): confirmed by another recognition of the object in this view at the
    // same place, or by a second frame centred on it at the zoom that fits its distance.
    const FoundObject* other = object.unconfirmed ? &*object.unconfirmed : nullptr;
    if (auto earlier = found_entry(object.name); !other && earlier != found_.end()) {
      other = &*earlier;
    }
    if (other == nullptr && !task.retake) {
      t.decision = Decision::ToConfirm;
      transitions_.push_back(t);
      Task c;
      c.retake = true;
      c.request.camera = point_camera_at(frame.camera, f.image_point, fit_zoom, camera_model_);
      c.request.step = SearchStep::Final;
      c.objects.push_back({object.name, d, std::move(f)});
      push_request(std::move(c));
      return;
    }
    // (A retake with nothing to compare with is itself the second look its first frame asked
    // for, checked against that frame's distance.)
    if (other != nullptr && (other->position_m - f.position_m).norm() >
                                options_.confirm_max_disagreement * d->distance_m) {
      t.decision = Decision::Unconfirmed;
      transitions_.push_back(t);
      return;  // an earlier recognition that disagrees stays; an unconfirmed one is dropped
    }
  }
  transitions_.push_back(t);
  // Localized from the part it showed, then taken again whole.
  auto again =
      retake(fit_zoom, point_camera_at(frame.camera, f.image_point, fit_zoom, camera_model_), d);
  if (auto earlier = found_entry(object.name); earlier != found_.end()) {
    *earlier = std::move(f);  // a retake's recognition
  } else {
    found_.push_back(std::move(f));
  }
  // A found (unique) object is no longer looked for anywhere in this view.
  for (auto& pending : queue_) {
    auto& objs = pending.objects;
    objs.erase(std::remove_if(objs.begin(), objs.end(),
                              [&](const PendingObject& p) { return p.name == object.name; }),
               objs.end());
    pending.request.objects.clear();
    for (const auto& o : objs) pending.request.objects.push_back(o.name);
  }
  queue_.erase(std::remove_if(queue_.begin(), queue_.end(),
                              [](const Task& t2) { return t2.objects.empty(); }),
               queue_.end());
  if (again) push_request(std::move(*again));
}

void VisualSearch::process(const Frame& frame) {
  if (queue_.empty()) throw std::invalid_argument("visual search: no request is pending");
  if (frame.image.empty()) throw std::invalid_argument("visual search: empty frame");
  if (frame.image.depth() != CV_8U ||
      (frame.image.channels() != 1 && frame.image.channels() != 3 && frame.image.channels() != 4)) {
    throw std::invalid_argument("visual search: frame must be 8-bit grey, BGR or BGRA");
  }
  if (!(frame.camera.zoom > 0.0)) throw std::invalid_argument("visual search: zoom must be > 0");
  if (frame.image.cols != options_.image_width_px || frame.image.rows != options_.image_height_px) {
    throw std::invalid_argument(
        "visual search: frame is " + std::to_string(frame.image.cols) + "x" +
        std::to_string(frame.image.rows) + ", the camera options say " +
        std::to_string(options_.image_width_px) + "x" + std::to_string(options_.image_height_px));
  }
  const Task task = queue_.front();
  queue_.pop_front();
  ++frames_;
  const double zc = frame.camera.zoom;
  const cv::Size image_size = frame.image.size();

  // SIFT of the frame, from its own resolution (sift_coarse_frames) or doubled, each extracted at
  // most once and only when some object needs it.
  std::unique_ptr<SiftFeatures> coarse_sift, doubled_sift;
  const FrameSift frame_sift = [&](bool doubled) -> const SiftFeatures& {
    doubled = doubled || !options_.sift_coarse_frames;
    auto& f = doubled ? doubled_sift : coarse_sift;
    if (!f) f = std::make_unique<SiftFeatures>(extract_sift(frame.image, cv::Mat(), doubled));
    return *f;
  };
  // Receptive fields shared by objects trained with the same fields and labelling stride.
  std::vector<std::pair<ReceptiveFieldOptions, ReceptiveFields>> fields_cache;
  auto fields_for = [&](const ReceptiveFieldOptions& f, int stride) -> const ReceptiveFields& {
    for (const auto& [opts, rf] : fields_cache) {
      if (rf.stride == stride && opts == f) return rf;
    }
    fields_cache.emplace_back(f, compute_receptive_fields(frame.image, f, stride));
    return fields_cache.back().second;
  };

  if (task.request.step == SearchStep::Final) {
    for (const auto& o : task.objects) {
      if (!task.retake && found_entry(o.name) != found_.end()) continue;
      recognize_in(task, o, frame, std::nullopt, zc, frame_sift);
    }
    return;
  }

  std::vector<ZoomWindow> middle_windows;
  std::vector<Task> final_tasks;
  for (const auto& o : task.objects) {
    if (found_entry(o.name) != found_.end()) continue;
    const ObjectModel& model = db_.get(o.name);
    // Attention on every training photo, each against its own threshold; the object's
    // hypotheses are those of the photo whose strongest one beats its threshold by the largest
    // ratio. Each photo's threshold is learned on that photo's own densities (and
    // backgrounds), so raw similarities of different photos are not comparable, their ratio to
    // the threshold is; and the paper scores a frame against one training histogram an object,
    // so the best photo's matrix, its distance estimate and its zoom windows are kept as they
    // are rather than mixed (several photos' windows would only add frames).
    VoteMatrix vm;
    std::vector<Hypothesis> hyps;
    size_t best_photo = 0;
    double best_ratio = -1.0;
    for (size_t i = 0; i < model.photo_count(); ++i) {
      const PhotoModel& p = model.photo(i);
      VoteMatrix pvm =
          compute_vote_matrix(fields_for(p.rfch.fields, p.rfch.label_stride), p.rfch, options_);
      auto phyps = object_hypotheses(pvm, p.rfch, p.threshold, options_);
      if (phyps.empty()) continue;
      const double ratio =
          p.threshold > 0.0 ? phyps.front().score / p.threshold : phyps.front().score;
      if (ratio > best_ratio) {
        best_ratio = ratio;
        best_photo = i;
        vm = std::move(pvm);
        hyps = std::move(phyps);
      }
    }
    const PhotoModel& photo = model.photo(best_photo);
    Transition t{task.request.id, task.request.step, o.name, Decision::NoHypothesis, zc, 0.0,
                 std::nullopt,    std::nullopt};
    if (hyps.empty()) {
      transitions_.push_back(t);
      continue;
    }
    const double hfov = camera_model_.hfov_rad(zc);
    DistanceEstimate d = estimate_distance_from_votes(
        vm, hyps.front(), photo.threshold, model.width_m, model.height_m, hfov, options_);
    ZoomRequirement zf = required_magnification(d.distance_m, model.width_m, model.height_m,
                                                photo.training_size_px(), camera_model_);
    // SIFT refines the distance when the object is big enough in this frame for it, by this
    // frame's votes or by the estimate that led here: an object larger than the training image
    // (a middle window zoomed on a close one) splits into several vote clusters, and the
    // strongest one alone puts it many times too far.
    double sift_distance_m = d.distance_m;
    if (o.previous && o.previous->distance_m < d.distance_m &&
        required_magnification(o.previous->distance_m, model.width_m, model.height_m,
                               photo.training_size_px(), camera_model_)
                .unclamped < options_.sift_distance_below_magnification * zc) {
      sift_distance_m = o.previous->distance_m;
    }
    if (sift_distance_m < d.distance_m ||
        zf.unclamped < options_.sift_distance_below_magnification * zc) {
      // SIFT around the object only, when it is small in the frame (sift_distance_window).
      const double f = camera_model_.focal_px(zc), k = options_.sift_distance_window;
      const cv::Point2d c = hyps.front().image_point;
      const cv::Size2d window(
          std::max<double>(d.bounding_box_px.width, f * model.width_m / sift_distance_m) * k,
          std::max<double>(d.bounding_box_px.height, f * model.height_m / sift_distance_m) * k);
      const bool in_window = k > 0 && window.area() < 0.5 * image_size.area();
      const cv::Rect window_px(
          cv::Point(cv::Point2d(c.x - window.width / 2, c.y - window.height / 2)),
          cv::Size(window));
      auto sift_distance = [&] {
        SiftFeatures local;
        if (in_window)
          local = extract_sift_in(frame.image, window_px, !options_.sift_coarse_frames);
        const SiftFeatures& features = in_window ? local : frame_sift(false);
        // Every photo's matches, each with its own region's size; the estimate of the most
        // matches is kept.
        std::optional<DistanceEstimate> best;
        size_t best_of = 0;
        for (size_t i = 0; i < model.photo_count(); ++i) {
          const PhotoModel& p = model.photo(i);
          auto matches = match_sift(p.sift, features, options_.sift_ratio);
          // With the geometric check, only matches that agree on one plane give a distance: a
          // few chance matches on a small, far object are otherwise taken for a close one. A
          // homography fits any four matches, so it is evidence only with an adequate number of
          // inliers.
          if (options_.geometric_check) {
            matches = geometric_inliers(matches, p, options_);
            if (static_cast<int>(matches.size()) < options_.sift_adequate_matches) {
              matches.clear();
            }
          }
          auto ds = estimate_distance_from_sift(matches, model.width_m, p.roi.width,
                                                image_size.width, hfov, options_);
          // A few matches' median moved objects metres away (sift_distance_min_inliers).
          if (ds && ds->matches < options_.sift_distance_min_inliers) ds.reset();
          if (ds && (!best || ds->matches > best->matches)) {
            best = ds;
            best_of = i;
          }
        }
        return std::pair{best, best_of};
      };
      if (const auto [ds, of] = sift_distance(); ds) {
        d = *ds;
        zf = required_magnification(d.distance_m, model.width_m, model.height_m,
                                    model.photo(of).training_size_px(), camera_model_);
      }
    }
    t.final_zoom = zf.magnification;
    t.distance = d;
    if (task.request.step == SearchStep::Initial && o.reach > 0.0 &&
        options_.planned_reach_factor > 0.0 &&
        d.distance_m > options_.planned_reach_factor * o.reach) {
      t.decision = Decision::BeyondReach;
      transitions_.push_back(t);
      continue;
    }
    if (zc * options_.recognition_skip_factor >= zf.magnification) {
      t.decision = Decision::RecognizeNow;
      transitions_.push_back(t);
      recognize_in(task, o, frame, d, zf.magnification, frame_sift);
      continue;
    }
    const double desired_middle = options_.middle_magnification_max * zf.magnification;
    const bool close_to_middle = zc * options_.middle_repeat_factor >= desired_middle;
    bool to_final;
    if (task.request.step == SearchStep::Initial) {
      to_final = close_to_middle;
      t.decision = to_final ? Decision::ShortcutToFinal : Decision::ToMiddle;
    } else {
      to_final = close_to_middle || task.middle_repeats >= options_.max_middle_repeats;
      t.decision = to_final ? Decision::ToFinal : Decision::RepeatMiddle;
    }
    transitions_.push_back(t);
    std::vector<cv::Point2d> points;
    for (const auto& h : hyps) points.push_back(h.image_point);
    const double w = image_size.width;
    if (to_final) {
      const double width = w * zc / zf.magnification;
      auto windows = group_hypotheses(o.name, points, {width, width * image_size.height / w},
                                      image_size, zf.magnification);
      windows = reduce_zoom_windows(std::move(windows), options_.window_removal_overlap,
                                    options_.window_removal_hypothesis_ratio);
      for (const auto& win : windows) {
        Task next;
        const cv::Point2d centre(win.rect.x + win.rect.width / 2.0,
                                 win.rect.y + win.rect.height / 2.0);
        next.request.camera =
            point_camera_at(frame.camera, centre, zf.magnification, camera_model_);
        next.request.step = SearchStep::Final;
        next.objects.push_back({o.name, d, std::nullopt});
        final_tasks.push_back(std::move(next));
      }
    } else {
      const double zmax =
          std::min(options_.max_zoom, options_.middle_magnification_max * zf.magnification);
      const double zmin = std::min(zmax, options_.middle_magnification_min * zf.magnification);
      const double min_width = std::min(w, w * zc / zmax);
      const double max_width = std::min(w, w * zc / zmin);
      auto windows =
          group_hypotheses(o.name, points, {min_width, min_width * image_size.height / w},
                           image_size, zf.magnification);
      windows = reduce_zoom_windows(std::move(windows), options_.window_removal_overlap,
                                    options_.window_removal_hypothesis_ratio);
      for (auto& win : windows) {
        win.min_width_px = min_width;
        win.max_width_px = max_width;
        middle_windows.push_back(std::move(win));
      }
    }
  }
  std::map<std::string, std::optional<DistanceEstimate>> estimates;
  for (const auto& t : transitions_) {
    if (t.request_id == task.request.id) estimates[t.object] = t.distance;
  }
  middle_windows = share_zoom_windows(std::move(middle_windows), image_size);
  for (const auto& win : middle_windows) {
    Task next;
    const cv::Point2d centre(win.rect.x + win.rect.width / 2.0, win.rect.y + win.rect.height / 2.0);
    const double zoom = zc * image_size.width / win.rect.width;
    next.request.camera = point_camera_at(frame.camera, centre, zoom, camera_model_);
    next.request.step = SearchStep::Middle;
    next.middle_repeats = task.request.step == SearchStep::Middle ? task.middle_repeats + 1 : 0;
    for (const auto& wo : win.objects) {
      if (std::none_of(next.objects.begin(), next.objects.end(),
                       [&](const PendingObject& p) { return p.name == wo.name; })) {
        next.objects.push_back({wo.name, estimates[wo.name], std::nullopt});
      }
    }
    push_request(std::move(next));
  }
  for (auto& t : final_tasks) push_request(std::move(t));
}

std::vector<CameraRequest> VisualSearch::pending_requests() const {
  std::vector<CameraRequest> out;
  for (const auto& task : queue_) out.push_back(task.request);
  return out;
}

std::vector<FoundObject> run_visual_search(VisualSearch& search, Camera& camera) {
  while (auto request = search.next_request()) {
    search.process(camera.capture(request->camera));
  }
  return search.found();
}

}  // namespace lookout::vision
