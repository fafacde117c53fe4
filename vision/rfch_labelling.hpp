// Labelling (rfch_notes.md, step 2): each lattice pixel gets the label of its nearest k-means
// centre, or none when even that centre is farther than the model's rejection distance; that is
// what suppresses the background, whose colours and textures the object does not have.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "vision/receptive_fields.hpp"
#include "vision/rfch_model.hpp"

namespace lookout::vision {

// Labels (CV_16S, -1 = rejected) by nearest centre (AVX2 when the CPU has it) on the model's
// lattice: one label per lattice pixel, lattice_size(fields.size, model.label_stride). Fields
// computed with stride 1 are sampled on the lattice; another stride that differs from the model's
// throws std::invalid_argument.
cv::Mat label_pixels(const ReceptiveFields& fields, const RfchModel& model);
// The same without AVX2 intrinsics; identical labels (for tests and benchmarks).
cv::Mat label_pixels_portable(const ReceptiveFields& fields, const RfchModel& model);

// The Euclidean distance of every descriptor (row, CV_32F) to its nearest centre, with no
// rejection: what training learns the rejection distance from.
std::vector<float> nearest_centre_distances(const cv::Mat& descriptors, const cv::Mat& centres);

}  // namespace lookout::vision
