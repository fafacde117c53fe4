#include "vision/vote_matrix.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/histogram_intersection.hpp"
#include "vision/rfch_labelling.hpp"

namespace lookout::vision {

cv::Rect VoteMatrix::cell_rect(int row, int col) const {
  return cv::Rect(col * cell_px, row * cell_px, cell_px, cell_px) &
         cv::Rect(0, 0, image_size.width, image_size.height);
}

cv::Point2d VoteMatrix::cell_centre(int row, int col) const {
  const cv::Rect r = cell_rect(row, col);
  return {r.x + r.width / 2.0, r.y + r.height / 2.0};
}

namespace {

VoteMatrix empty_vote_matrix(cv::Size image_size, int cell_px) {
  if (cell_px <= 0) throw std::invalid_argument("vote matrix: cell size must be positive");
  VoteMatrix vm;
  vm.cell_px = cell_px;
  vm.image_size = image_size;
  const int rows = (image_size.height + cell_px - 1) / cell_px;
  const int cols = (image_size.width + cell_px - 1) / cell_px;
  vm.votes = cv::Mat::zeros(rows, cols, CV_32F);
  return vm;
}

// The image size of a label image on the model's lattice, checked against the given one.
cv::Size labelled_image_size(const cv::Mat& labels, const RfchModel& model, cv::Size image_size) {
  CV_Assert(labels.type() == CV_16S);
  const int s = model.label_stride;
  if (image_size.empty()) return {labels.cols * s, labels.rows * s};
  if (lattice_size(image_size, s) != labels.size()) {
    throw std::invalid_argument("vote matrix: labels are not the stride-" + std::to_string(s) +
                                " lattice of the image size");
  }
  return image_size;
}

// The lattice pixels (x = i * stride) inside the image rectangle `r`.
cv::Rect lattice_rect(const cv::Rect& r, int stride) {
  auto first = [&](int v) { return (v + stride - 1) / stride; };  // smallest i with i*s >= v
  const int x0 = first(r.x), y0 = first(r.y);
  return {x0, y0, first(r.x + r.width) - x0, first(r.y + r.height) - y0};
}

// The lattice pixels of one cell: what its training density is scaled by (the density is per
// labelled lattice pixel).
int cell_lattice_pixels(const VoteMatrix& vm, int stride, int row, int col) {
  return lattice_rect(vm.cell_rect(row, col), stride).area();
}

// A cell's vote from its region's pairs counted afresh: the region is the square of
// `window_cells` cells centred on the cell, clipped to the image (the naive reference, and one
// cell scored again with other bin weights).
double counted_vote(const VoteMatrix& vm, const cv::Mat& labels, const RfchModel& model,
                    int window_cells, int row, int col, const RegionSimilarity& similarity) {
  const int half = window_cells / 2;
  const cv::Rect region = cv::Rect((col - half) * vm.cell_px, (row - half) * vm.cell_px,
                                   window_cells * vm.cell_px, window_cells * vm.cell_px) &
                          cv::Rect(0, 0, vm.image_size.width, vm.image_size.height);
  const cv::Rect lattice = lattice_rect(region, model.label_stride);
  const auto h = cooccurrence_histogram(labels, lattice, model.clusters(), model.lattice_radius());
  return similarity(h.data(), lattice.area());
}

// Histograms of windows of several cells from the per-cell histograms (summed-area table over
// the cell grid), then their intersections.
void score_windows(VoteMatrix& vm, const std::vector<int32_t>& cells, const RfchModel& model,
                   int window_cells) {
  const int bins = tri_size(model.clusters());
  const int rows = vm.rows(), cols = vm.cols();
  CooccurrenceHistogram& frame = vm.frame_pairs;
  frame.assign(bins, 0.0);
  for (size_t i = 0; i < cells.size(); ++i) frame[i % bins] += cells[i];
  const RegionSimilarity similarity(model, frame, static_cast<double>(vm.labels.total()),
                                    model.frame_background_weight);
  // sat[(r+1)*(cols+1)+(c+1)] = sum of cells [0..r] x [0..c].
  const size_t stride = static_cast<size_t>(cols + 1);
  std::vector<int64_t> sat((rows + 1) * stride * bins, 0);
  std::vector<int64_t> sat_px((rows + 1) * stride, 0);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int32_t* h = &cells[(static_cast<size_t>(r) * cols + c) * bins];
      int64_t* o = &sat[((r + 1) * stride + (c + 1)) * bins];
      const int64_t* up = &sat[(r * stride + (c + 1)) * bins];
      const int64_t* left = &sat[((r + 1) * stride + c) * bins];
      const int64_t* diag = &sat[(r * stride + c) * bins];
      for (int i = 0; i < bins; ++i) o[i] = h[i] + up[i] + left[i] - diag[i];
      sat_px[(r + 1) * stride + (c + 1)] = cell_lattice_pixels(vm, model.label_stride, r, c) +
                                           sat_px[r * stride + (c + 1)] +
                                           sat_px[(r + 1) * stride + c] - sat_px[r * stride + c];
    }
  }
  const int half = window_cells / 2;
  std::vector<int64_t> window(bins);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int r0 = std::max(0, r - half), r1 = std::min(rows, r + half + 1);
      const int c0 = std::max(0, c - half), c1 = std::min(cols, c + half + 1);
      const int64_t* a = &sat[(r1 * stride + c1) * bins];
      const int64_t* b = &sat[(r0 * stride + c1) * bins];
      const int64_t* d = &sat[(r1 * stride + c0) * bins];
      const int64_t* e0 = &sat[(r0 * stride + c0) * bins];
      const double px = static_cast<double>(sat_px[r1 * stride + c1] - sat_px[r0 * stride + c1] -
                                            sat_px[r1 * stride + c0] + sat_px[r0 * stride + c0]);
      for (int i = 0; i < bins; ++i) window[i] = a[i] - b[i] - d[i] + e0[i];
      vm.votes.at<float>(r, c) = static_cast<float>(similarity(window.data(), px));
    }
  }
}

// The labels present in one cell and its full K x K pair counts (row a: pairs from pixels
// labelled a). Rows of absent labels are zero, so a cell's nonzero bins are all in present rows.
struct CellCounts {
  const int32_t* full;
  const std::vector<int>& present;
  const uint8_t* is_present;  // K flags
};

// Calls `visit(bin, count)` once for every nonzero bin {a, b} of the folded (a <= b) histogram.
template <typename Visit>
void for_each_bin(const CellCounts& cell, int k, Visit&& visit) {
  for (const int a : cell.present) {
    const int32_t* row = &cell.full[static_cast<size_t>(a) * k];
    for (int b = 0; b < k; ++b) {
      if (b < a && cell.is_present[b]) continue;  // bin {b, a} was visited from row b
      const int32_t v = b == a ? row[a] : row[b] + cell.full[static_cast<size_t>(b) * k + a];
      if (v != 0) visit(tri_index(a, b, k), v);
    }
  }
}

// Per-cell cooccurrence counts of a label image on the model's lattice, cells of `cell_px` image
// pixels over an image of `image_size`: `on_cell(row, col, counts)` for every cell, row by row.
template <typename OnCell>
void accumulate_cells(const cv::Mat& labels, const RfchModel& model, int cell_px,
                      cv::Size image_size, int rows, int cols, OnCell&& on_cell) {
  CV_Assert(labels.type() == CV_16S);
  const int k = model.clusters();
  const int s = model.label_stride;
  const int w = labels.cols, h = labels.rows, r = model.lattice_radius();
  // Incremental histograms: `strip` holds, per lattice column, the label counts of the lattice
  // rows [y - r, y + r]; sliding along the row, `window` holds the counts of the (2r+1)^2 square
  // around (x, y). Every labelled pixel adds its window to row a_p of its cell's full K x K
  // histogram. Cost per pixel: O(K) contiguous additions, independent of the radius.
  std::vector<int32_t> strip(static_cast<size_t>(w) * k, 0);
  std::vector<int32_t> window(k);
  std::vector<int32_t> cell_row(static_cast<size_t>(cols) * k * k, 0);
  std::vector<std::vector<int>> present(cols);
  std::vector<uint8_t> is_present(static_cast<size_t>(cols) * k, 0);
  std::vector<int> cell_col(w);
  for (int x = 0; x < w; ++x) cell_col[x] = std::min(cols - 1, x * s / cell_px);
  auto strip_add = [&](int y, int delta) {
    if (y < 0 || y >= h) return;
    const auto* row = labels.ptr<int16_t>(y);
    for (int x = 0; x < w; ++x) {
      if (row[x] >= 0) strip[static_cast<size_t>(x) * k + row[x]] += delta;
    }
  };
  for (int y = 0; y < std::min(r, h); ++y) strip_add(y, +1);
  for (int cr = 0; cr < rows; ++cr) {
    const cv::Rect band = lattice_rect(cv::Rect(0, cr * cell_px, image_size.width, cell_px) &
                                           cv::Rect(0, 0, image_size.width, image_size.height),
                                       s);
    for (int y = band.y; y < std::min(h, band.y + band.height); ++y) {
      strip_add(y + r, +1);
      strip_add(y - r - 1, -1);
      std::fill(window.begin(), window.end(), 0);
      for (int x = 0; x < std::min(r, w); ++x) {
        const int32_t* src = &strip[static_cast<size_t>(x) * k];
        for (int b = 0; b < k; ++b) window[b] += src[b];
      }
      const auto* row = labels.ptr<int16_t>(y);
      for (int x = 0; x < w; ++x) {
        if (x + r < w) {
          const int32_t* __restrict src = &strip[static_cast<size_t>(x + r) * k];
          for (int b = 0; b < k; ++b) window[b] += src[b];
        }
        if (x - r - 1 >= 0) {
          const int32_t* __restrict src = &strip[static_cast<size_t>(x - r - 1) * k];
          for (int b = 0; b < k; ++b) window[b] -= src[b];
        }
        const int a = row[x];
        if (a < 0) continue;
        const int c = cell_col[x];
        if (!is_present[static_cast<size_t>(c) * k + a]) {
          is_present[static_cast<size_t>(c) * k + a] = 1;
          present[c].push_back(a);
        }
        int32_t* __restrict hist = &cell_row[(static_cast<size_t>(c) * k + a) * k];
        const int32_t* __restrict win = window.data();
        for (int b = 0; b < k; ++b) hist[b] += win[b];
        hist[a] -= 1;  // the pixel is not its own neighbour
      }
    }
    for (int c = 0; c < cols; ++c) {
      int32_t* full = &cell_row[static_cast<size_t>(c) * k * k];
      uint8_t* flags = &is_present[static_cast<size_t>(c) * k];
      on_cell(cr, c, CellCounts{full, present[c], flags});
      // Only present rows were written: clear them for the next row of cells.
      for (const int a : present[c]) {
        std::fill(full + static_cast<size_t>(a) * k, full + static_cast<size_t>(a + 1) * k, 0);
        flags[a] = 0;
      }
      present[c].clear();
    }
  }
}

// Folded upper-triangle histograms, cell-major.
std::vector<int32_t> cell_histograms(const cv::Mat& labels, const RfchModel& model, int cell_px,
                                     cv::Size image_size, int rows, int cols) {
  const int k = model.clusters(), bins = tri_size(k);
  std::vector<int32_t> folded(static_cast<size_t>(rows) * cols * bins, 0);
  accumulate_cells(labels, model, cell_px, image_size, rows, cols,
                   [&](int r, int c, const CellCounts& cell) {
                     int32_t* out = &folded[(static_cast<size_t>(r) * cols + c) * bins];
                     for_each_bin(cell, k, [&](int bin, int32_t v) { out[bin] = v; });
                   });
  return folded;
}

// One-cell regions scored straight from the counts: only nonzero bins add to the intersection, and
// the expected mass is the cell's lattice pixels times the training density's mass.
void score_cells(VoteMatrix& vm, const cv::Mat& labels, const RfchModel& model) {
  const int k = model.clusters();
  // With frame weights the frame's pairs must be known before any cell is scored: the cells'
  // nonzero bins are kept (row-major) and scored afterwards.
  const bool framed = model.frame_background_weight > 0.0;
  std::vector<std::pair<int, int32_t>> counts;
  std::vector<size_t> starts{0};
  CooccurrenceHistogram& frame = vm.frame_pairs;
  frame.assign(model.histogram.size(), 0.0);
  if (framed) {
    accumulate_cells(labels, model, vm.cell_px, vm.image_size, vm.rows(), vm.cols(),
                     [&](int, int, const CellCounts& cell) {
                       for_each_bin(cell, k, [&](int bin, int32_t v) {
                         counts.emplace_back(bin, v);
                         frame[bin] += v;
                       });
                       starts.push_back(counts.size());
                     });
    CV_Assert(starts.size() == static_cast<size_t>(vm.rows()) * vm.cols() + 1);
  }
  RegionSimilarity similarity(model, frame, static_cast<double>(labels.total()),
                              model.frame_background_weight);
  auto cell_pixels = [&](int r, int c) {
    return cell_lattice_pixels(vm, model.label_stride, r, c);
  };
  if (framed) {
    size_t cell = 0;
    for (int r = 0; r < vm.rows(); ++r) {
      for (int c = 0; c < vm.cols(); ++c, ++cell) {
        similarity.begin(cell_pixels(r, c));
        similarity.add(&counts[starts[cell]], starts[cell + 1] - starts[cell]);
        vm.votes.at<float>(r, c) = static_cast<float>(similarity.similarity());
      }
    }
    return;
  }
  std::vector<int32_t> frame_full(static_cast<size_t>(k) * k, 0);  // K x K pairs
  accumulate_cells(labels, model, vm.cell_px, vm.image_size, vm.rows(), vm.cols(),
                   [&](int r, int c, const CellCounts& cell) {
                     similarity.begin(cell_pixels(r, c));
                     for_each_bin(cell, k, [&](int bin, int32_t v) { similarity.add(bin, v); });
                     vm.votes.at<float>(r, c) = static_cast<float>(similarity.similarity());
                     // The frame's pairs, row by row of present labels: a bin-by-bin sum in the
                     // loop above costs the vote matrix a tenth more.
                     for (const int a : cell.present) {
                       const int32_t* row = &cell.full[static_cast<size_t>(a) * k];
                       int32_t* out = &frame_full[static_cast<size_t>(a) * k];
                       for (int b = 0; b < k; ++b) out[b] += row[b];
                     }
                   });
  for (int a = 0; a < k; ++a) {
    for (int b = a; b < k; ++b) {
      frame[tri_index(a, b, k)] = b == a ? frame_full[static_cast<size_t>(a) * k + a]
                                         : frame_full[static_cast<size_t>(a) * k + b] +
                                               frame_full[static_cast<size_t>(b) * k + a];
    }
  }
}

}  // namespace

VoteMatrix compute_vote_matrix(const cv::Mat& labels, const RfchModel& model, int cell_px,
                               int window_cells, cv::Size image_size) {
  VoteMatrix vm = empty_vote_matrix(labelled_image_size(labels, model, image_size), cell_px);
  vm.labels = labels;
  vm.label_stride = model.label_stride;
  vm.window_cells = window_cells;
  if (window_cells == 1) {
    score_cells(vm, labels, model);
    return vm;
  }
  score_windows(vm, cell_histograms(labels, model, cell_px, vm.image_size, vm.rows(), vm.cols()),
                model, window_cells);
  return vm;
}

VoteMatrix compute_vote_matrix_naive(const cv::Mat& labels, const RfchModel& model, int cell_px,
                                     int window_cells, cv::Size image_size) {
  VoteMatrix vm = empty_vote_matrix(labelled_image_size(labels, model, image_size), cell_px);
  // The frame's pairs, counted directly.
  const CooccurrenceHistogram frame =
      model.frame_background_weight > 0.0
          ? cooccurrence_histogram(labels, model.clusters(), model.lattice_radius())
          : CooccurrenceHistogram(model.histogram.size(), 0.0);
  const RegionSimilarity similarity(model, frame, static_cast<double>(labels.total()),
                                    model.frame_background_weight);
  for (int r = 0; r < vm.rows(); ++r) {
    for (int c = 0; c < vm.cols(); ++c) {
      vm.votes.at<float>(r, c) =
          static_cast<float>(counted_vote(vm, labels, model, window_cells, r, c, similarity));
    }
  }
  return vm;
}

VoteMatrix compute_vote_matrix(const ReceptiveFields& fields, const RfchModel& model,
                               const VisionOptions& options) {
  return compute_vote_matrix(label_pixels(fields, model), model, options.vote_cell_px,
                             options.vote_window_cells, fields.size);
}

VoteMatrix compute_vote_matrix(const cv::Mat& image, const RfchModel& model,
                               const VisionOptions& options) {
  return compute_vote_matrix(compute_receptive_fields(image, model.fields, model.label_stride),
                             model, options);
}

double frame_weighted_vote(const VoteMatrix& vm, const RfchModel& model, int row, int col,
                           double frame_weight) {
  if (vm.labels.empty() || vm.frame_pairs.size() != model.histogram.size()) {
    throw std::invalid_argument(
        "frame-weighted vote: the vote matrix has no labels or frame pairs");
  }
  if (row < 0 || col < 0 || row >= vm.rows() || col >= vm.cols()) {
    throw std::invalid_argument("frame-weighted vote: no cell (" + std::to_string(row) + ", " +
                                std::to_string(col) + ")");
  }
  const RegionSimilarity similarity(model, vm.frame_pairs, static_cast<double>(vm.labels.total()),
                                    frame_weight);
  return counted_vote(vm, vm.labels, model, vm.window_cells, row, col, similarity);
}

double image_similarity(const cv::Mat& image, const RfchModel& model) {
  const ReceptiveFields rf = compute_receptive_fields(image, model.fields, model.label_stride);
  const cv::Mat labels = label_pixels(rf, model);
  // The whole image as a single cell of the efficient vote matrix.
  const int side = std::max(rf.size.width, rf.size.height);
  const std::vector<int32_t> h = cell_histograms(labels, model, side, rf.size, 1, 1);
  // The background weights alone: a zoomed object fills the frame (frame_background_weight).
  return RegionSimilarity(model)(h.data(), static_cast<double>(labels.total()));
}

}  // namespace lookout::vision
