#include "vision/cooccurrence.hpp"

#include <algorithm>
#include <cstdint>

namespace lookout::vision {

CooccurrenceHistogram cooccurrence_histogram(const cv::Mat& labels, const cv::Rect& region,
                                             int clusters, int radius_px) {
  CV_Assert(labels.type() == CV_16S);
  CooccurrenceHistogram h(tri_size(clusters), 0.0);
  const cv::Rect r = region & cv::Rect(0, 0, labels.cols, labels.rows);
  for (int y = r.y; y < r.y + r.height; ++y) {
    const auto* row = labels.ptr<int16_t>(y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      const int a = row[x];
      if (a < 0) continue;
      const int y0 = std::max(0, y - radius_px), y1 = std::min(labels.rows - 1, y + radius_px);
      const int x0 = std::max(0, x - radius_px), x1 = std::min(labels.cols - 1, x + radius_px);
      for (int yy = y0; yy <= y1; ++yy) {
        const auto* nrow = labels.ptr<int16_t>(yy);
        for (int xx = x0; xx <= x1; ++xx) {
          const int b = nrow[xx];
          if (b < 0 || (yy == y && xx == x)) continue;
          h[tri_index(a, b, clusters)] += 1.0;
        }
      }
    }
  }
  return h;
}

CooccurrenceHistogram cooccurrence_histogram(const cv::Mat& labels, int clusters, int radius_px) {
  return cooccurrence_histogram(labels, cv::Rect(0, 0, labels.cols, labels.rows), clusters,
                                radius_px);
}

}  // namespace lookout::vision
