#include "vision/zoom_windows.hpp"

#include <gtest/gtest.h>

namespace lookout::vision {
namespace {

const cv::Size kImage(320, 240);

bool holds(const cv::Rect2d& r, cv::Point2d p) {
  return p.x >= r.x && p.x <= r.x + r.width && p.y >= r.y && p.y <= r.y + r.height;
}

TEST(GroupHypotheses, CoversEveryHypothesisWithFewestGreedyWindows) {
  // Two clusters far apart and a lone point: three windows of 80 x 60.
  const std::vector<cv::Point2d> h{{20, 20},   {40, 30},   {50, 45},
                                   {250, 200}, {270, 210}, {160, 120}};
  const auto w = group_hypotheses("cup", h, {80, 60}, kImage, 4.0);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].hypothesis_count(), 3);  // the richest placement first
  EXPECT_EQ(w[1].hypothesis_count(), 2);
  EXPECT_EQ(w[2].hypothesis_count(), 1);
  for (const auto& p : h) {
    int n = 0;
    for (const auto& win : w) n += holds(win.rect, p);
    EXPECT_GE(n, 1) << p;
  }
  for (const auto& win : w) {
    EXPECT_DOUBLE_EQ(win.rect.width, 80);
    EXPECT_DOUBLE_EQ(win.rect.height, 60);
    EXPECT_GE(win.rect.x, 0);  // kept inside the image
    EXPECT_GE(win.rect.y, 0);
    EXPECT_LE(win.rect.x + win.rect.width, 320);
    EXPECT_EQ(win.objects.at(0).name, "cup");
    EXPECT_DOUBLE_EQ(win.objects.at(0).final_magnification, 4.0);
  }
}

ZoomWindow window(cv::Rect2d r, int hypotheses, const std::string& name = "book") {
  ZoomWindow w;
  w.rect = r;
  WindowObject o{name, {}, 3.0};
  for (int i = 0; i < hypotheses; ++i) o.hypotheses.push_back({r.x + 1 + i * 0.1, r.y + 1});
  w.objects.push_back(o);
  w.min_width_px = w.max_width_px = r.width;
  return w;
}

TEST(ReduceZoomWindows, RemovesAPoorWindowOverlappingARichOne) {
  // B overlaps A by 50% of its area; A holds 3x B's hypotheses: B goes.
  auto out =
      reduce_zoom_windows({window({0, 0, 100, 75}, 6), window({50, 0, 100, 75}, 2)}, 0.2, 3.0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].hypothesis_count(), 6);
}

TEST(ReduceZoomWindows, KeepsWindowsBelowEitherCondition) {
  // Rich partner but only 10% overlap.
  EXPECT_EQ(reduce_zoom_windows({window({0, 0, 100, 75}, 6), window({90, 0, 100, 75}, 2)}, 0.2, 3.0)
                .size(),
            2u);
  // Large overlap but the partner holds only 2.5x.
  EXPECT_EQ(reduce_zoom_windows({window({0, 0, 100, 75}, 5), window({50, 0, 100, 75}, 2)}, 0.2, 3.0)
                .size(),
            2u);
}

ZoomWindow sized(cv::Point2d hyp, double min_w, double max_w, const std::string& name) {
  ZoomWindow w;
  w.objects.push_back({name, {hyp}, 5.0});
  w.min_width_px = min_w;
  w.max_width_px = max_w;
  w.rect = window_at(hyp, max_w, kImage);
  return w;
}

TEST(ShareZoomWindows, MergesAnotherObjectsWindowThatFitsWithinTheBand) {
  // Rice at (100,100) and book at (130,110), bands [75, 80] and [70, 76] px: the union needs 30 px
  // width, so the book joins the rice window (shrunk to 75 px, at most min(80, 76)).
  const auto out = share_zoom_windows(
      {sized({100, 100}, 75, 80, "rice"), sized({130, 110}, 70, 76, "book")}, kImage);
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0].objects.size(), 2u);
  EXPECT_EQ(out[0].objects[0].name, "rice");
  EXPECT_EQ(out[0].objects[1].name, "book");
  EXPECT_DOUBLE_EQ(out[0].rect.width, 75);
  EXPECT_LE(out[0].max_width_px, 76);
  EXPECT_TRUE(holds(out[0].rect, {100, 100}));
  EXPECT_TRUE(holds(out[0].rect, {130, 110}));
}

TEST(ShareZoomWindows, KeepsWindowsThatWouldExceedTheMaximumSize) {
  // 120 px apart: no window of at most 80 px holds both.
  const auto out = share_zoom_windows(
      {sized({60, 100}, 75, 80, "rice"), sized({180, 100}, 70, 76, "book")}, kImage);
  ASSERT_EQ(out.size(), 2u);
  for (const auto& w : out) {
    EXPECT_EQ(w.objects.size(), 1u);
    EXPECT_DOUBLE_EQ(w.rect.width, w.min_width_px);  // shrunk to the minimum first
  }
}

TEST(ShareZoomWindows, ExpandsTheContainerUpToTheSmallerMaximum) {
  // Union needs 78 px wide: above the rice minimum (60) but within min(80, 90).
  const auto out = share_zoom_windows(
      {sized({100, 100}, 60, 80, "rice"), sized({178, 100}, 50, 90, "pad")}, kImage);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].rect.width, 78, 1e-9);
  EXPECT_EQ(out[0].objects.size(), 2u);
}

}  // namespace
}  // namespace lookout::vision
