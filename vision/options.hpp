// Every tuning parameter of the vision library (paper section 3 and the RFCH notes), with the
// paper's values as defaults, and their validation. Plain values: no DDS, no runtime.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/camera.hpp"

namespace lookout::vision {

// Which receptive-field responses make up a pixel's descriptor (rfch_notes.md, step 1). Each
// enabled response is computed at every scale in `scales_px` on a Gaussian-smoothed image.
struct ReceptiveFieldOptions {
  bool normalized_colour = true;  // r = R/(R+G+B), g = G/(R+G+B) (two components)
  bool intensity = true;          // (R+G+B)/3 in [0, 1]; the only colour cue on grey images
  // Beyond the notes: the intensity response is multiplied by this. Intensity is the response that
  // follows the lighting most: the simulator shades a face at 0.82-1.0 of its photo's brightness
  // (a real camera's exposure varies likewise), and at full weight a darker face takes other
  // centres or none. At 0.4 a 10% darker face keeps most of its labels while a plain white wall
  // is still rejected for the grey carton (at 0.25-0.3 it is not) (docs/EVALUATION.md,
  // "Intensity weight").
  double intensity_weight = 0.4;
  bool gradient_magnitude = true;              // |grad| of the smoothed intensity
  bool laplacian = true;                       // Laplacian of the smoothed intensity
  std::vector<double> scales_px = {1.0, 2.0};  // Gaussian sigma in pixels
  // Weights that bring the derivative responses into the [0, 1]-ish range of colour values.
  double derivative_weight = 4.0;
  bool operator==(const ReceptiveFieldOptions&) const = default;
};

struct RfchOptions {
  ReceptiveFieldOptions fields;
  int clusters = 80;  // k-means centres learned from the training object
  int kmeans_attempts = 3;
  int kmeans_iterations = 30;
  int max_training_samples = 20000;  // pixels sampled from the training region for k-means
  // A pixel is unlabelled when its distance to the nearest centre exceeds this quantile of the
  // training pixels' own nearest-centre distances times `rejection_factor` (rfch_notes.md,
  // step 2). Learned per object and stored in its model.
  double rejection_quantile = 0.95;
  double rejection_factor = 1.0;
  // Beyond the notes: the training region is also learned rescaled by these factors (centres from
  // all scales' pixels, histogram averaged over scales), since an object is searched for at many
  // distances. {1.0} learns from the training image alone (the notes). With best_training_scale,
  // {1, 0.25} detects small objects farther in the simulator evaluation and keeps the carton
  // strongest in the real grey box_in_scene.png, which {1, 0.5, 0.25} with one averaged histogram
  // loses to the book. The third scale, 0.06, is a 320 px training image seen at about 4 m (an
  // 18 px trackball): with scale_mass_tolerance it takes the wall's 4 m detection from 12% to
  // 48-56% (docs/EVALUATION.md, "## Vision"). Scales below 1 are learned at four sampling phases.
  std::vector<double> training_scales = {1.0, 0.25, 0.06};
  // Beyond the notes: the rejection distance also keeps the training region's labels at these
  // brightness gains (the largest of the gains' quantiles), since a camera sees a face darker or
  // brighter than its photo: the simulator shades a face at 0.82-1.0 of its photo with a
  // per-frame gain of +-4%, and a real camera's exposure varies as much. Centres and histograms
  // stay the photo's. {1.0}: the photo's brightness alone (the notes). With it, a mostly white
  // object (the generator's `cards`, 8 of the 22 misses on the test seeds, covered but not
  // recognized) shaded at 0.82 had every receptive field rejected (vote matrix maximum 0).
  std::vector<double> training_gains = {1.0, 0.8};
  // Beyond the notes: with several training scales, keep one histogram per scale and let a region
  // score its best match over them (the object at the distance that fits it best), instead of
  // one histogram averaged over the scales. The centres are learned from all scales either way.
  bool best_training_scale = true;
  // Beyond the notes: a smaller training scale's histogram expects fewer pairs per pixel (a small
  // object's pixels have few object neighbours), so a region dense with labelled pairs, like a
  // close textured object, would fill it easily and outscore the full-size histogram. Against
  // every histogram but the first, a region's intersection is divided by the larger of the
  // expected mass and its own pair mass over this tolerance. 1 (the default) asks a region to
  // match a smaller scale in its number of pairs too; 2 lets the box of box_in_scene.png lose to
  // a small textured patch. 0 turns it off.
  double scale_mass_tolerance = 1.0;
  // Beyond the notes: with background images at training (the automatic threshold's), each
  // histogram bin weighs e / (e + background_weight * b) in the intersection, e the object's pair
  // density and b the backgrounds' (learn_background_weights), so that pairs background shows as
  // often as the object count less. 0: every bin weighs 1 (the notes). With the intensity weight
  // (fields.intensity_weight), 64 puts the strongest hypothesis on the object at 3.5-4 m on the
  // office background in 52-72% of the images instead of 36-56% (at full intensity weight 24-56%
  // instead of 4-28%, but the mostly grey robot, shaded darker than its photo, was then missed in
  // 3 of 6 three_rooms searches; docs/EVALUATION.md, "Intensity weight").
  double background_weight = 64.0;
  // Beyond the notes, the same against the frame being searched (Swain and Ballard's ratio
  // histogram): each bin's weight is further lowered to e / (e / w + frame_background_weight * f),
  // f the frame's own pairs per lattice pixel, so that pairs the whole frame is full of (the
  // office wall's, whatever it shows) count less than the object's rarer ones. An object that
  // fills the frame lowers its bins about evenly, which the normalized intersection cancels. 0
  // (off) by default: 64 puts the strongest hypothesis on the object at 3.5 m on the office
  // background in 68-76% of the images instead of 60% and its RFCH error over all images at
  // 3.5-4 m at 19-35% instead of 32-45%, but a large close object's cells then vote unevenly and
  // its 1x distance at 0.5 m reads 45-60% off, and the limit below that mends it costs whole
  // searches (docs/EVALUATION.md, "Frame weights"). The sanity check scores a whole zoomed image
  // with the background weights alone.
  double frame_background_weight = 0.0;
  int radius_px = 10;  // cooccurrence neighbourhood: pairs within this Chebyshev distance
  // Beyond the notes, for speed: pixels are labelled, and pairs counted, only on the lattice of
  // every label_stride_px-th pixel in x and y (the filters still see every pixel; the radius stays
  // in image pixels). 1 labels every pixel; 2 is about 2.5x faster per object and frame with the
  // same detection rates within noise (docs/BENCHMARKS.md, docs/EVALUATION.md).
  int label_stride_px = 2;
  // Intersection divided by the expected (training density) mass of the region, so that rejected
  // pixels lower the score; or, when true, by the smaller of that and the region's own mass
  // (rfch_notes.md step 4's alternative), so that a cell only partly on the object can score 1.
  bool normalize_by_smaller_mass = false;
};

// How the detection threshold of an object is set (paper 5.1 asks for an automatic one).
struct ThresholdOptions {
  // Training image rescaled by these factors gives the positive cell similarities.
  std::vector<double> positive_scales = {1.0, 0.6, 0.35};
  // A low quantile: true hypotheses are rarely neglected. 0.15 rather than 0.25: a far object's
  // cells, partly background, score below most of its training cells; in the evaluation the wall's
  // 3-4 m detection rates go 28-4% -> 44-12%, the whole search finds 61 of 80 instead of 53, false
  // hypotheses rise by about a tenth (docs/EVALUATION.md).
  double positive_quantile = 0.15;
  double negative_quantile = 0.99;  // of cell similarities on background images
  // Threshold = negative + blend * (positive - negative) when positive > negative, else the
  // positive quantile itself.
  double blend = 0.35;
};

struct VisionOptions {
  // Camera (paper 1.2): the paper's camera (common/camera.hpp) by default; camera() gives the
  // description these make.
  int image_width_px = kPaperCamera.width_px;
  int image_height_px = kPaperCamera.height_px;
  double hfov_at_1x_deg = kPaperCamera.hfov_deg;
  double min_zoom = kPaperCamera.zoom_min;
  double max_zoom = kPaperCamera.zoom_max;
  CameraDescription camera() const {
    CameraDescription c;
    c.width_px = image_width_px;
    c.height_px = image_height_px;
    c.hfov_deg = hfov_at_1x_deg;
    c.zoom_min = min_zoom;
    c.zoom_max = max_zoom;
    return c;
  }
  // Takes the image size, field of view and zoom range of `c` (a live camera's).
  void set_camera(const CameraDescription& c) {
    image_width_px = c.width_px;
    image_height_px = c.height_px;
    hfov_at_1x_deg = c.hfov_deg;
    min_zoom = c.zoom_min;
    max_zoom = c.zoom_max;
  }

  // Detection (paper 3.2).
  int vote_cell_px = 15;
  // The histogram of a cell is taken over a square of this many cells centred on it (1: the cell
  // alone). Pairs always reach `radius_px` beyond the region.
  int vote_window_cells = 1;
  // Beyond the paper: a cell is a hypothesis only if it also reaches this fraction of the frame's
  // strongest hypothesis for the object (0: the paper's rule). Each hypothesis costs the search a
  // zoom, and on a textured background most weak ones are false: 0.5 takes the office
  // background's true hypotheses at 1-2 m from 24-37% to 46-67%. With the final frame after an
  // over-zoomed miss (retake_zoom_factor), the office's whole searches find 2 more objects of 120
  // in a sixth fewer frames, the wall's as many (docs/EVALUATION.md, "Weak hypotheses").
  double hypothesis_strongest_fraction = 0.5;
  // Beyond the paper: ... and its vote with frame weights of this weight (Swain and Ballard's
  // ratio histogram, as RfchOptions::frame_background_weight scores a whole matrix) must reach the
  // fraction of the largest such vote among the frame's hypotheses; the strongest is always kept,
  // so every distance estimate stays the same. Pairs the whole frame is full of (the office's
  // back wall, a tiled photo of books) then count less: at 3-4 m on the office 63 of seed 0's 229
  // false hypotheses go, and 3 of its 69 true ones. 64 takes the true hypotheses at 4 m over both
  // backgrounds from 28-32% to 33-41% over six seeds, 1-2 of 50 images fewer detected; the office's
  // whole searches find 37/38/38 of 40 instead of 37/39/39 in a tenth fewer frames
  // (docs/EVALUATION.md, "Frame-weighted hypotheses"). 0: off.
  double hypothesis_frame_weight = 64.0;
  RfchOptions rfch;
  ThresholdOptions threshold;

  // Distance estimation (paper 3.3.1): a step of the monotone path may rise by this fraction of
  // the hypothesis's score (0: the paper's strict rule).
  double association_tolerance = 0.0;
  // Beyond the paper: associated cells must also reach this fraction of the hypothesis's score, so
  // that the region does not run along background just above a low threshold (the cup's cells
  // along the office table's edge: 0.11-0.48 m for a cup 1.2-2 m away). 0: the paper's rule.
  double association_peak_fraction = 0.5;
  // Beyond the paper: the associated cells' bounding box is snapped to the extent of labelled
  // pixels (the object's own colours and textures), grown while the lattice column or row just
  // outside it has at least this fraction labelled and trimmed where an edge column or row has
  // less, so that the box is not cut to whole cells nor to the part of the object whose votes
  // rise monotonically; its width is then at most its height times the object's aspect (a box
  // grown along a table edge grows one way). 0: the paper's box of cells. 0.7 with the vote mass
  // below (which sets the width of objects at most 3 cells wide, where the snap grows into
  // background) and association_peak_fraction: median error at 0.5-1 m 19-29% -> 4-12%, and the
  // evaluation's whole search needs 2.2-2.4 frames per search at 0.5 m instead of 6-11
  // (docs/EVALUATION.md).
  double distance_label_fraction = 0.7;
  // ... and kept within this many cells of the box of the cells above the threshold connected to
  // the hypothesis (-1: anywhere): the cup's orange labels the office table, and its snapped box
  // grew across the frame (0.5 m read 44-53% too close; 18-35% with 1, 6-9% with 0, which cuts the
  // wall's mouse pad at 1 m to 32%; docs/EVALUATION.md, "Sub-cell objects").
  int distance_label_region_margin_cells = 1;
  // Beyond the paper: when the associated cells span at most this many cells in width and height,
  // the apparent width is from the vote mass around them (vote_mass_width in distance.hpp), not
  // from the box of whole cells. 0: the paper's box. 3 brought the median error over images whose
  // strongest hypothesis is on the object to 7-32% at 1.5-4 m (paper's box: 12-84%;
  // docs/EVALUATION.md); larger limits undercount textured objects close by.
  int distance_vote_mass_cells = 3;
  // ... and only while the box (snapped, after the aspect rule) is at most this many cells wide:
  // with frame weights a large close object's cells vote unevenly, few reach half the peak, and
  // their vote mass undercounts it (the office's 0.5 m read 45-60% off; 8 mends that). 0 (the
  // default): no limit, since with 8 the evaluation's whole searches on the wall found 29 of 40
  // instead of 35 (zoomed frames' distances from the box; docs/EVALUATION.md, "Frame weights").
  int distance_vote_mass_max_box_cells = 0;
  // Beyond the paper: the vote mass counts each cell's vote above this quantile of the frame's
  // votes (the background's level). 0.5, the median, is low on a textured background, where the
  // cells around a small object vote like it; the upper quartile took the office's median error on
  // the object from 18-37% to 15-29% at 2-3 m over three seeds, the wall's staying within 22%
  // (docs/EVALUATION.md, "The vote mass's background level").
  double distance_vote_mass_background_quantile = 0.75;
  // Beyond the paper: the vote of a cell wholly on the object is taken as at least this, so that
  // an object under one cell, whose peak cell it only partly covers, is not counted as filling it
  // (and then only the 2 x 2 cells holding it count; vote_mass_width in distance.hpp). The office's
  // cup votes 0.24 in a cell it covers to 93%. 0: the peak's vote. 0.25 took the office's median
  // error over all images at 3.5-4 m from 32-45% to 13-27% over three seeds; the wall's, whose
  // rejected surroundings lower a small object's votes, rose from 7-23% to 14-27% at 2-4 m
  // (docs/EVALUATION.md, "Sub-cell objects").
  double distance_vote_mass_full_cell_vote = 0.25;
  // Distance estimation (paper 3.3.2).
  int sift_adequate_matches = 10;
  int sift_rough_matches = 4;
  // Beyond the paper (whose median is over all matches: false): the median is taken only over
  // the matches that agree with one homography (RANSAC, ransac_reprojection_px), so that
  // mismatches with random scale ratios do not count; the match counts above are then of inliers.
  // Median error at 1.5 m 13-14% -> 6-7% in the simulator evaluation (docs/EVALUATION.md).
  bool sift_distance_inliers = true;
  // Beyond the paper, for speed: SIFT for a distance estimate in the initial and middle steps is
  // extracted only in a window this many times the object's expected size (from the vote-matrix
  // estimate) around its strongest hypothesis, or in the whole frame when that window would
  // cover half of it. 0: always the whole frame.
  double sift_distance_window = 2.0;

  // Three-step search (paper 3.1).
  double sift_distance_below_magnification = 3.0;  // SIFT when required zoom < 3x current
  double middle_repeat_factor = 1.8;               // repeat middle when not within 1.8x
  double recognition_skip_factor = 1.2;            // recognise now when within 1.2x of final
  int max_middle_repeats = 2;                      // bound on repeated middle steps per window
  // Beyond the paper: an object recognized in a frame zoomed more than this many times past the
  // final zoom of its recognition's distance showed only a part of it (an estimate that put it
  // too far); it is localized from that part, then taken once more at that final zoom, and the
  // new recognition, when there is one, replaces the first. An object not recognized in such a
  // frame is taken once at the final zoom too (docs/EVALUATION.md, "Weak hypotheses").
  double retake_zoom_factor = 1.5;

  // Zoom windows (paper 3.4).
  double window_removal_overlap = 0.20;  // fraction of the smaller window's area
  double window_removal_hypothesis_ratio = 3.0;
  double middle_magnification_min = 0.70;  // fraction of the final magnification
  double middle_magnification_max = 0.75;

  // Training: the training image is first scaled down so its region of interest fits the camera
  // image, as the object appears when it fills the image at the final zoom; a high-resolution
  // photo would otherwise give far more SIFT features (and finer textures) than any frame can.
  bool training_fit_camera_image = true;

  // Recognition (paper 3.5).
  // Without the geometric check only: the paper's rule, matches at least this fraction of the
  // object's training SIFT features. With the check it is not used: it made the decision depend
  // on how many features a training photo happens to have (4 chance matches pass for a 42-feature
  // photo, 8 true ones fail for a 400-feature one; issue 23).
  double recognition_fraction = 0.05;
  double sift_ratio = 0.8;  // Lowe's ratio test
  // Beyond the paper: at least this many matches after the ratio test, whatever the training
  // photo's feature count (a homography fits any 4, so fewer prove nothing).
  int recognition_min_matches = 6;
  // With the geometric check: at least this many matches at distinct places on one homography
  // (RANSAC, ransac_reprojection_px); SIFT's several keys at one point count once. Chance matches
  // of 15 opencv-doc photos trained as objects in frames of 18 other scenes reached 4-5 (every 4
  // fit exactly; the paper's 5% accepted 71 of those frames), true ones dozens at the final zoom.
  // With 4 (and 4 matches) the evaluation's 1x recognitions on eval_office and eval_wall (seed 0)
  // reported 18 and 2 wrong objects of 662 trials each, with 6 none (docs/EVALUATION.md,
  // "Recognition that holds up").
  int recognition_min_inliers = 6;
  // With the geometric check, the training region's outline mapped by the homography must be
  // convex, not mirrored, of at least this area (px^2; a 10 x 10 px object is below what RFCH
  // detects, paper 3.2's cell is 15 px) and at most recognition_max_outline_image_area times the
  // image's (a frame zoomed past the object shows a part of it, retake_zoom_factor; more than 16
  // images' worth is a degenerate homography). Not tuned: no true recognition of the evaluation
  // comes near either bound.
  double recognition_min_outline_px = 100.0;
  double recognition_max_outline_image_area = 16.0;
  // ... its width/height at most this many times the training region's, or its inverse: an
  // upright face seen 70 degrees off axis narrows 3x; a homography of chance matches is far
  // stranger. Not tuned.
  double recognition_max_aspect_change = 3.0;
  // ... and the distance its size gives (distance_from_outline) within this factor of the
  // estimate that led to the frame (vote matrix or SIFT), so that a plane of chance matches far
  // too large or small for the object is refused; a refused one is looked at once more at the
  // zoom that fits the outline's distance (VisualSearch), since the estimate may be the wrong
  // one. 0: not checked. On the evaluation's office (seed 0) with 0 or 5 a wrong plane reported
  // the rice 10.3 m off at 4 m; with 3 none, and with the second look all objects found that were
  // found before, and one more (docs/EVALUATION.md, "Recognition that holds up").
  double recognition_max_distance_ratio = 3.0;
  // Beyond the paper: the median of keypoint scale ratios (paper 3.3.2) gives a recognition's or
  // the middle step's distance only when this many matches on one homography back it: the
  // paper's "rough" estimate from 4 (sift_rough_matches) reported objects metres away on unseen
  // worlds (issue 23). With the geometric check a recognition's distance is its verified
  // outline's (Adequate from this many inliers, else Rough): with the vote matrix's estimate
  // instead, recognitions from 6-9 inliers put office_room's mousepad 2.4 m and three_rooms' cup
  // 0.8 m off. 10: the paper's "adequate" count.
  int sift_distance_min_inliers = 10;
  // Beyond the paper: a recognition from fewer inliers than that is reported only when it is
  // confirmed: by another recognition of the object in the same view, or by one more frame
  // centred on it at the zoom that fits its distance, placing it within
  // confirm_max_disagreement times its distance of the first. On the 30 test seeds of
  // 2026-12-21 (docs/EVALUATION.md) 26 reports came from 6-9 inliers: 19 within 0.15 m and 4
  // more than 0.3 m off (0.43-1.81 m, every wrong report but two). A chance plane rarely comes
  // back at the same place in a second frame; a true one does. Designed after reading those
  // wrong reports (their errors were 19-57% of their distance; the true ones' a few percent);
  // the 0.2 between the two is not tuned.
  bool confirm_rough_recognitions = true;
  double confirm_max_disagreement = 0.2;
  // Beyond the paper: an object on the floor has its centre at half its height. Where the
  // estimate puts the object's bottom below this height (metres), it is placed where its viewing
  // ray crosses that plane instead, if that moves it along the ray by at most
  // `floor_max_distance_change` of its distance: seen from above, the ray's crossing is better
  // conditioned than a distance from a few SIFT matches. Of the test seeds' finds more than
  // 0.15 m off with the pose refined, 7 of 11 were floor objects estimated 0.05-0.30 m too high
  // (docs/EVALUATION.md, "The pose refined, objects on the floor"). 0: off.
  double floor_max_bottom_m = 0.3;
  double floor_max_distance_change = 0.5;
  // The paper's distance interval (2.1.3) at look time: a view is planned to find an object only
  // as far as its planned locations reach (the view's reach for it); with a factor f > 0, a
  // hypothesis of the first step whose distance estimate is more than f times that reach is not
  // followed, as its farther locations are other views'. Off (0) by default: with f = 3 (the
  // estimates' error the recognition check allows) the planned search took 14% less robot time
  // on test seeds 1060-1069 but found 53 of 57 coverable objects instead of 57 of 58, as it no
  // longer found objects from beyond the planned range where their own views saw them poorly
  // (docs/EVALUATION.md, "The view's reach").
  double planned_reach_factor = 0.0;
  // Beyond the paper, for speed: the three-step search describes a frame by SIFT from the frame's
  // own resolution (a quarter of the cost of Lowe's doubled image, extract_sift) for its distance
  // estimates and recognition; the doubled frame is described too only when the coarse one does
  // not recognize an object that passed the sanity check. Five-object search 79 ms instead of 266
  // (docs/BENCHMARKS.md); office_room and three_rooms found all six objects in 12 of 12 runs with
  // it. false: Lowe's doubled frame.
  bool sift_coarse_frames = true;
  // Sanity check: RFCH similarity of the whole zoomed image must reach this fraction of the
  // object's threshold before SIFT is run.
  double sanity_check_factor = 0.5;
  bool geometric_check = false;  // beyond the paper: homography with RANSAC over the matches
  double ransac_reprojection_px = 5.0;

  // Throws std::invalid_argument naming the key and its allowed range.
  void validate() const;
};

// Reads options from a YAML file (OpenCV's "%YAML:1.0" first line is accepted): the keys are the
// member names above, `rfch`, `rfch.fields` and `threshold` as nested maps, booleans as 0/1 (or
// true/false), lists as sequences; absent keys keep their defaults. Read with the project's YAML
// layer. Throws std::invalid_argument naming the file, the line and the key on malformed YAML, an
// unknown key, a wrong type or a value out of range.
VisionOptions load_vision_options(const std::filesystem::path& file);

}  // namespace lookout::vision
