// Receptive field cooccurrence histograms (RFCH, rfch_notes.md), the attention of paper 3.2, one
// header per idea; this one includes them all:
//   receptive_fields.hpp        step 1: each pixel's filter responses, on a lattice
//   rfch_labelling.hpp          step 2: labels by nearest k-means centre, with rejection
//   cooccurrence.hpp            step 3: label pairs within a radius, counted in a histogram
//   rfch_model.hpp              what is learned from one training image of an object
//   rfch_training.hpp           learning it (k-means, training densities, background weights)
//   histogram_intersection.hpp  step 4: the one similarity formula every score uses
//   vote_matrix.hpp             step 5: the per-object vote matrix (paper Figure 4), and the
//                               whole-image similarity of the sanity check (paper 3.5)
//   hypotheses.hpp              paper 3.2: the vote matrix's local maxima above the threshold
#pragma once

#include "vision/cooccurrence.hpp"
#include "vision/histogram_intersection.hpp"
#include "vision/hypotheses.hpp"
#include "vision/receptive_fields.hpp"
#include "vision/rfch_labelling.hpp"
#include "vision/rfch_model.hpp"
#include "vision/rfch_training.hpp"
#include "vision/vote_matrix.hpp"
