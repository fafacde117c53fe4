// Distance to an object (paper 3.3): from the vote matrix (3.3.1: the cells associated with the
// strongest hypothesis by a monotonically increasing 8-connected path, their bounding box width)
// and from SIFT scale ratios (3.3.2: median over matches; >= 10 adequate, >= 4 rough, fewer not
// used).
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/options.hpp"
#include "vision/rfch.hpp"
#include "vision/sift.hpp"

namespace lookout::vision {

struct DistanceEstimate {
  enum class Method { VoteMatrix, Sift };
  enum class Quality { Adequate, Rough };
  double distance_m = 0.0;
  Method method = Method::VoteMatrix;
  Quality quality = Quality::Rough;
  int matches = 0;               // SIFT matches used (SIFT only)
  double apparent_width_px = 0;  // D_vote, or W_tr * S_real / S_tr for the median match
  cv::Rect bounding_box_px;      // associated cells (vote matrix only)
};

// D = W_real * (W_im / (2 * w_px)) / tan(alpha / 2): the pinhole depth at which an object of
// width W_real spans w_px of an image W_im pixels wide with horizontal field of view alpha.
double distance_from_apparent_width(double width_m, double apparent_width_px, int image_width_px,
                                    double hfov_rad);

// Cells (x = column, y = row) above `threshold` reachable from the hypothesis through
// 8-connected steps that never increase in value away from it (so values increase monotonically
// along the path towards the hypothesis).
// Beyond the paper, `tolerance` (a fraction of the hypothesis's score) lets a step rise by that
// much away from the hypothesis, so that texture noise inside the object does not cut the region
// short; 0 is the paper's strict rule.
std::vector<cv::Point> associated_cells(const VoteMatrix& votes, const Hypothesis& hypothesis,
                                        double threshold, double tolerance = 0.0);

// Bounding box in pixels of the cells, clipped to the image.
cv::Rect cells_bounding_box(const VoteMatrix& votes, const std::vector<cv::Point>& cells);

// The box snapped to the extent of the vote matrix's labelled pixels (see
// VisionOptions::distance_label_fraction): grown while the lattice column or row just outside
// has at least `min_fraction` labelled, edge columns and rows with less trimmed. The box itself
// when the vote matrix carries no labels.
cv::Rect snap_box_to_labels(const VoteMatrix& votes, const cv::Rect& box, double min_fraction);

// Beyond the paper, for objects a few cells wide, whose box of whole cells quantizes the width
// (one 15 px cell is 4.8 m for a 0.2 m object): the object's area from the votes of the
// associated cells and their 8 neighbours, each cell counted by its vote above the background's
// level (the `background_quantile` of the frame's votes; 0.5: the median) as a fraction of the
// peak's (clamped to [0, 1]), and the width of a box of that area with the object's aspect
// (width / height). With `full_cell_vote` above the peak (a cell wholly on the object votes
// about that, so the peak's cell is only partly on it) the cells count against it instead, and
// when the 2 x 2 cells holding the peak's (cells.front(), the hypothesis's) and its strongest
// neighbours count under one cell, the object lies within them and they alone give the area.
// nullopt when neither holds and the associated box is more than `max_cells` cells wide or high,
// or when the peak is not above the background's level.
std::optional<double> vote_mass_width(const VoteMatrix& votes, const std::vector<cv::Point>& cells,
                                      double peak, double aspect, int max_cells,
                                      double background_quantile = 0.5,
                                      double full_cell_vote = 0.0);

// Paper 3.3.1 with the strongest hypothesis, and the options' rules beyond it: associated cells
// within association_tolerance of a monotone path and reaching association_peak_fraction of its
// score; with distance_label_fraction > 0 the box is snapped to the labelled pixels (kept within
// distance_label_region_margin_cells cells of the box of the cells above the threshold connected
// to the hypothesis; -1: anywhere), and with the object's height (0: unknown) its width is at
// most its height times the object's aspect; with distance_vote_mass_cells > 0 and the height,
// the width is vote_mass_width()'s (distance_vote_mass_background_quantile,
// distance_vote_mass_full_cell_vote) when it applies and that box is at most
// distance_vote_mass_max_box_cells cells wide (0: any). What the search, `lookout detect` and the
// evaluation use.
DistanceEstimate estimate_distance_from_votes(const VoteMatrix& votes, const Hypothesis& strongest,
                                              double threshold, double width_m, double height_m,
                                              double hfov_rad, const VisionOptions& options);

// Paper 3.3.2: each match gives D = W_real * (W_im * S_tr / (2 * W_tr * S_real)) / tan(alpha/2);
// the median is returned, Adequate with >= options.sift_adequate_matches, Rough with
// >= options.sift_rough_matches, nullopt with fewer. With options.sift_distance_inliers, only
// the matches consistent with one RANSAC homography count.
std::optional<DistanceEstimate> estimate_distance_from_sift(const std::vector<SiftMatch>& matches,
                                                            double width_m, int training_width_px,
                                                            int image_width_px, double hfov_rad,
                                                            const VisionOptions& options);

}  // namespace lookout::vision
