// Receptive fields (rfch_notes.md, step 1): each pixel's descriptor of filter responses
// (normalized colour, intensity, gradient magnitude, Laplacian) on a Gaussian-smoothed image, at
// one or more scales, kept on the lattice of every `stride`-th pixel.
#pragma once

#include <opencv2/core.hpp>

#include "vision/options.hpp"

namespace lookout::vision {

// Receptive-field descriptors on the labelling lattice: every `stride`-th pixel in x and y of an
// image of `size` pixels (stride 1: every pixel). `descriptors` has one row per lattice pixel
// (row-major lattice order) and one CV_32F column per response.
struct ReceptiveFields {
  cv::Size size;  // of the image, pixels
  int stride = 1;
  cv::Mat descriptors;
};

// Lattice of an image labelled on every `stride`-th pixel: ceil(size / stride) in each direction.
cv::Size lattice_size(cv::Size image_size, int stride);

// Number of responses per pixel for these options.
int descriptor_length(const ReceptiveFieldOptions& fields);

// Accepts 8-bit grey (1 channel), BGR (3) or BGRA (4) images. The filters run on the whole image;
// only the lattice of `stride` keeps descriptors. Throws std::invalid_argument on an empty image,
// another type or a stride below 1.
ReceptiveFields compute_receptive_fields(const cv::Mat& image, const ReceptiveFieldOptions& fields,
                                         int stride = 1);

}  // namespace lookout::vision
