#include "vision/hypotheses.hpp"

#include <algorithm>

namespace lookout::vision {

std::vector<Hypothesis> find_hypotheses(const VoteMatrix& vm, double threshold,
                                        double strongest_fraction) {
  std::vector<Hypothesis> out;
  for (int r = 0; r < vm.rows(); ++r) {
    for (int c = 0; c < vm.cols(); ++c) {
      const float v = vm.at(r, c);
      if (v <= threshold) continue;
      bool peak = true;
      for (int dr = -1; dr <= 1 && peak; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          if (dr == 0 && dc == 0) continue;
          const int rr = r + dr, cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= vm.rows() || cc >= vm.cols()) continue;
          const float n = vm.at(rr, cc);
          const bool earlier = dr < 0 || (dr == 0 && dc < 0);
          // Strictly above earlier neighbours, at least equal to later ones: one peak per plateau.
          if (n > v || (n == v && earlier)) {
            peak = false;
            break;
          }
        }
      }
      if (peak) out.push_back({r, c, v, vm.cell_centre(r, c)});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
  if (!out.empty()) {
    const float weakest = static_cast<float>(strongest_fraction) * out.front().score;
    std::erase_if(out, [&](const Hypothesis& h) { return h.score < weakest; });
  }
  return out;
}

std::vector<Hypothesis> object_hypotheses(const VoteMatrix& vm, const RfchModel& model,
                                          double threshold, const VisionOptions& options) {
  auto hyps = find_hypotheses(vm, threshold, options.hypothesis_strongest_fraction);
  if (!(options.hypothesis_frame_weight > 0.0) || hyps.size() < 2 || vm.frame_pairs.empty()) {
    return hyps;
  }
  std::vector<double> framed(hyps.size());
  for (size_t i = 0; i < hyps.size(); ++i) {
    framed[i] =
        frame_weighted_vote(vm, model, hyps[i].row, hyps[i].col, options.hypothesis_frame_weight);
  }
  const double weakest =
      options.hypothesis_strongest_fraction * *std::max_element(framed.begin(), framed.end());
  std::vector<Hypothesis> kept{hyps.front()};
  for (size_t i = 1; i < hyps.size(); ++i) {
    if (framed[i] >= weakest) kept.push_back(hyps[i]);
  }
  return kept;
}

}  // namespace lookout::vision
