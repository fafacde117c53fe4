// Hypotheses (paper 3.2): the vote cells that beat their 8 neighbours and the object's threshold,
// and, beyond the paper, reach a fraction of the strongest one, by their votes and by their
// frame-weighted votes.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "vision/options.hpp"
#include "vision/rfch_model.hpp"
#include "vision/vote_matrix.hpp"

namespace lookout::vision {

// A vote cell above the object's threshold that beats its 8 neighbours (paper 3.2), and reaches
// `strongest_fraction` of the strongest such cell (VisionOptions::hypothesis_strongest_fraction).
struct Hypothesis {
  int row = 0;
  int col = 0;
  float score = 0.0f;
  cv::Point2d image_point;  // centre of the cell, pixels
};

// Sorted by decreasing score. Ties between neighbours go to the earlier cell in raster order.
std::vector<Hypothesis> find_hypotheses(const VoteMatrix& votes, double threshold,
                                        double strongest_fraction = 0.0);

// The hypotheses of one object as the search and the tools take them: find_hypotheses with the
// options' strongest fraction, and, with VisionOptions::hypothesis_frame_weight, without the
// hypotheses whose frame-weighted votes stay under that fraction of the largest such vote among
// them. The strongest hypothesis is always kept.
std::vector<Hypothesis> object_hypotheses(const VoteMatrix& votes, const RfchModel& model,
                                          double threshold, const VisionOptions& options);

}  // namespace lookout::vision
