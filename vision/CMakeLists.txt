# lookout_vision: the pure vision library of paper section 3 (OpenCV, Eigen; no DDS, no runtime).
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d calib3d imgcodecs)
find_package(Eigen3 REQUIRED NO_MODULE)

# RFCH (rfch_notes.md) is one file per idea: receptive fields, labelling, cooccurrence, training,
# histogram intersection, vote matrix, hypotheses; vision/rfch.hpp includes them all.
set(LOOKOUT_RFCH_SOURCES
  receptive_fields.cpp
  rfch_labelling.cpp
  cooccurrence.cpp
  rfch_training.cpp
  histogram_intersection.cpp
  vote_matrix.cpp
  hypotheses.cpp
)
add_library(lookout_vision
  camera_image.cpp
  distance.cpp
  localization.cpp
  objects_file.cpp
  object_database.cpp
  options.cpp
  recognition.cpp
  ${LOOKOUT_RFCH_SOURCES}
  sift.cpp
  threshold.cpp
  visual_search.cpp
  zoom.cpp
  zoom_windows.cpp
)
target_link_libraries(lookout_vision PUBLIC ${OpenCV_LIBS} Eigen3::Eigen lookout_common)
# OpenCV's headers warn under C++20 (enum arithmetic): include them as system headers.
target_include_directories(lookout_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# The labelling and vote matrix loops are written to vectorize; -O3 lets GCC do it (all of RFCH,
# as when it was one file).
set_source_files_properties(${LOOKOUT_RFCH_SOURCES} PROPERTIES COMPILE_OPTIONS "-O3")
