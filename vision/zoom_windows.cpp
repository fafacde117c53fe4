#include "vision/zoom_windows.hpp"

#include <algorithm>
#include <limits>

namespace lookout::vision {
namespace {

bool contains(const cv::Rect2d& r, const cv::Point2d& p) {
  return p.x >= r.x && p.x <= r.x + r.width && p.y >= r.y && p.y <= r.y + r.height;
}

struct Bounds {
  double x0 = std::numeric_limits<double>::max(), y0 = std::numeric_limits<double>::max();
  double x1 = std::numeric_limits<double>::lowest(), y1 = std::numeric_limits<double>::lowest();
  void add(const cv::Point2d& p) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  cv::Point2d centre() const { return {(x0 + x1) / 2.0, (y0 + y1) / 2.0}; }
  // Width of the smallest window with aspect `aspect` (height / width) holding the points.
  double needed_width(double aspect) const { return std::max(x1 - x0, (y1 - y0) / aspect); }
};

Bounds window_bounds(const ZoomWindow& w) {
  Bounds b;
  for (const auto& o : w.objects) {
    for (const auto& p : o.hypotheses) b.add(p);
  }
  return b;
}

}  // namespace

int ZoomWindow::hypothesis_count() const {
  int n = 0;
  for (const auto& o : objects) n += static_cast<int>(o.hypotheses.size());
  return n;
}

cv::Rect2d window_at(cv::Point2d centre, double width_px, cv::Size image_size) {
  const double aspect = static_cast<double>(image_size.height) / image_size.width;
  const double w = std::min(width_px, static_cast<double>(image_size.width));
  const double h = std::min(w * aspect, static_cast<double>(image_size.height));
  const double x = std::clamp(centre.x - w / 2.0, 0.0, image_size.width - w);
  const double y = std::clamp(centre.y - h / 2.0, 0.0, image_size.height - h);
  return {x, y, w, h};
}

std::vector<ZoomWindow> group_hypotheses(const std::string& object,
                                         const std::vector<cv::Point2d>& hypotheses,
                                         cv::Size2d window_size, cv::Size image_size,
                                         double final_magnification) {
  std::vector<ZoomWindow> out;
  std::vector<bool> covered(hypotheses.size(), false);
  size_t remaining = hypotheses.size();
  const double ww = std::min(window_size.width, static_cast<double>(image_size.width));
  const double wh = std::min(window_size.height, static_cast<double>(image_size.height));
  while (remaining > 0) {
    // The best placement of a fixed-size window has a covered point on its left edge and one on
    // its top edge, so only those candidates are tried.
    size_t best_count = 0;
    std::vector<size_t> best_members;
    for (size_t i = 0; i < hypotheses.size(); ++i) {
      if (covered[i]) continue;
      for (size_t j = 0; j < hypotheses.size(); ++j) {
        if (covered[j]) continue;
        const cv::Rect2d cand(hypotheses[i].x, hypotheses[j].y, ww, wh);
        if (!contains(cand, hypotheses[i]) || !contains(cand, hypotheses[j])) continue;
        std::vector<size_t> members;
        for (size_t k = 0; k < hypotheses.size(); ++k) {
          if (!covered[k] && contains(cand, hypotheses[k])) members.push_back(k);
        }
        if (members.size() > best_count) {
          best_count = members.size();
          best_members = std::move(members);
        }
      }
    }
    ZoomWindow w;
    WindowObject o{object, {}, final_magnification};
    Bounds b;
    for (size_t k : best_members) {
      covered[k] = true;
      o.hypotheses.push_back(hypotheses[k]);
      b.add(hypotheses[k]);
    }
    remaining -= best_members.size();
    w.rect = window_at(b.centre(), ww, image_size);
    w.objects.push_back(std::move(o));
    w.min_width_px = w.max_width_px = w.rect.width;
    out.push_back(std::move(w));
  }
  return out;
}

std::vector<ZoomWindow> reduce_zoom_windows(std::vector<ZoomWindow> windows, double overlap,
                                            double ratio) {
  std::vector<bool> removed(windows.size(), false);
  // Poorest first, so a window is judged against partners that are themselves kept.
  std::vector<size_t> order(windows.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return windows[a].hypothesis_count() < windows[b].hypothesis_count();
  });
  for (size_t i : order) {
    const double area = windows[i].rect.area();
    for (size_t j = 0; j < windows.size(); ++j) {
      if (j == i || removed[j]) continue;
      const double inter = (windows[i].rect & windows[j].rect).area();
      if (area > 0 && inter / area > overlap &&
          windows[j].hypothesis_count() >= ratio * windows[i].hypothesis_count()) {
        removed[i] = true;
        break;
      }
    }
  }
  std::vector<ZoomWindow> out;
  for (size_t i = 0; i < windows.size(); ++i) {
    if (!removed[i]) out.push_back(std::move(windows[i]));
  }
  return out;
}

std::vector<ZoomWindow> share_zoom_windows(std::vector<ZoomWindow> windows, cv::Size image_size) {
  const double aspect = static_cast<double>(image_size.height) / image_size.width;
  for (auto& w : windows) {
    const Bounds b = window_bounds(w);
    const double width = std::max(w.min_width_px, b.needed_width(aspect));
    w.rect = window_at(b.centre(), width, image_size);
  }
  std::vector<std::string> names;
  for (const auto& w : windows) {
    for (const auto& o : w.objects) {
      if (std::find(names.begin(), names.end(), o.name) == names.end()) names.push_back(o.name);
    }
  }
  auto owned_by = [](const ZoomWindow& w, const std::string& name) {
    return !w.objects.empty() && w.objects.front().name == name;
  };
  std::vector<bool> removed(windows.size(), false);
  for (const auto& a : names) {
    for (const auto& bname : names) {
      if (a == bname) continue;
      for (size_t i = 0; i < windows.size(); ++i) {
        if (removed[i] || !owned_by(windows[i], a)) continue;
        for (size_t j = 0; j < windows.size(); ++j) {
          if (j == i || removed[j] || !owned_by(windows[j], bname)) continue;
          Bounds b = window_bounds(windows[i]);
          for (const auto& o : windows[j].objects) {
            for (const auto& p : o.hypotheses) b.add(p);
          }
          const double limit = std::min(windows[i].max_width_px, windows[j].max_width_px);
          const double width =
              std::max({windows[i].rect.width, windows[j].min_width_px, b.needed_width(aspect)});
          if (width > limit + 1e-9) continue;
          const cv::Rect2d merged = window_at(b.centre(), width, image_size);
          bool holds_all = true;
          for (const auto& o : windows[i].objects) {
            for (const auto& p : o.hypotheses) holds_all = holds_all && contains(merged, p);
          }
          for (const auto& o : windows[j].objects) {
            for (const auto& p : o.hypotheses) holds_all = holds_all && contains(merged, p);
          }
          if (!holds_all) continue;
          windows[i].rect = merged;
          windows[i].min_width_px = std::max(windows[i].min_width_px, windows[j].min_width_px);
          windows[i].max_width_px = limit;
          for (auto& o : windows[j].objects) windows[i].objects.push_back(std::move(o));
          windows[j].objects.clear();
          removed[j] = true;
        }
      }
    }
  }
  std::vector<ZoomWindow> out;
  for (size_t i = 0; i < windows.size(); ++i) {
    if (!removed[i]) out.push_back(std::move(windows[i]));
  }
  return out;
}

}  // namespace lookout::vision
