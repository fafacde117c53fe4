// Zoom windows (paper 3.4.1, 3.4.2): hypotheses grouped into regions of the image to magnify,
// reduced when a window overlaps a much richer one, and shared across objects when one object's
// window can hold another's hypotheses within the middle-step magnification band.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace lookout::vision {

struct WindowObject {
  std::string name;
  std::vector<cv::Point2d> hypotheses;  // image points of this object's hypotheses in the window
  double final_magnification = 1.0;     // absolute zoom of Eq. 1 for this object
};

struct ZoomWindow {
  cv::Rect2d rect;  // in the current image, pixels; the image's aspect ratio
  std::vector<WindowObject> objects;
  // Allowed widths (pixels of the current image); equal outside window sharing.
  double min_width_px = 0.0;
  double max_width_px = 0.0;
  int hypothesis_count() const;
};

// Paper 3.4.1 grouping: windows of `window_size` placed greedily, each where it covers the most
// not yet covered hypotheses, then centred on the hypotheses it covers and kept inside the image,
// until every hypothesis is covered.
std::vector<ZoomWindow> group_hypotheses(const std::string& object,
                                         const std::vector<cv::Point2d>& hypotheses,
                                         cv::Size2d window_size, cv::Size image_size,
                                         double final_magnification);

// Paper 3.4.1 reduction: a window overlapping another by more than `overlap` (of its own area)
// whose partner holds at least `ratio` times its hypotheses is removed. Hypotheses of a removed
// window are not lost for the object: they were near a richer window.
std::vector<ZoomWindow> reduce_zoom_windows(std::vector<ZoomWindow> windows, double overlap,
                                            double ratio);

// Paper 3.4.2 sharing. Each window carries its allowed width range (from the 0.70-0.75 band of its
// object's final magnification). All windows are first shrunk to their minimum width; then for
// every ordered pair of objects (A, B), a window of B whose hypotheses fit in a window of A,
// expanded if needed up to the smaller of their maximum widths, is removed and B joins A's window.
std::vector<ZoomWindow> share_zoom_windows(std::vector<ZoomWindow> windows, cv::Size image_size);

// The window of the given width (image aspect) centred as near `centre` as the image allows.
cv::Rect2d window_at(cv::Point2d centre, double width_px, cv::Size image_size);

}  // namespace lookout::vision
