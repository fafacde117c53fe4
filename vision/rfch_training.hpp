// Training (rfch_notes.md, steps 2 and 6): an object's RFCH model learned from one training
// image, its pixels' receptive fields clustered by k-means (at several scales and sampling
// phases), its training densities counted on its own labels, and, beyond the notes, bin weights
// learned against background images.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "vision/options.hpp"
#include "vision/rfch_model.hpp"

namespace lookout::vision {

// Whether learn_rfch_model learns a training scale for an object region of `region` pixels: one
// that leaves it under 2 x 2 pixels has nothing to learn.
bool training_scale_learned(cv::Size region, double scale);

// Learns centres, rejection distance and the training histogram from the pixels of `roi` (the
// object). Throws std::invalid_argument on an empty image or ROI outside the image.
RfchModel learn_rfch_model(const cv::Mat& image, const cv::Rect& roi, const RfchOptions& options);

// Beyond the notes: weighs each bin of every training density by how much more often the object
// than background shows its pairs, w = e / (e + weight * b), with e the training density and b the
// pairs per lattice pixel of the background images (each resized to `image_size`), which must not
// contain the object. Bins that background shows as often as the object then count less in the
// intersection. Throws std::invalid_argument on an empty background image.
void learn_background_weights(RfchModel& model, const std::vector<cv::Mat>& backgrounds,
                              double weight, cv::Size image_size);

}  // namespace lookout::vision
