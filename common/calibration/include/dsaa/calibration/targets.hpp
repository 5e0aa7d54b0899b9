// Surveyed targets measured in their images (thesis 3.2.3: "the target's pixel in each image"):
// one bright target (a white disc on a dark plate, docs/calibration.md) per image; its centre is
// the intensity-weighted centroid of the disc above the plate's local background.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace dsaa::calibration {

struct TargetMeasureOptions {
  double min_area_px = 12;     // a bright blob smaller than this is noise, not a target
  double min_contrast = 10;    // the target's brightness above the image median, in noise sigmas
  int background_ring_px = 4;  // width of the ring around the disc that gives the local background
};

struct TargetMeasurement {
  double u_px = 0, v_px = 0;  // the centroid (0-based, centre of the top-left pixel at 0, 0)
  double sigma_px = 0;        // its 1-sigma error from the image noise alone (per axis, the larger)
  double snr = 0;             // disc level above the local background, in noise sigmas
  double area_px = 0;         // pixels above the detection threshold
  double diameter_px = 0;     // of the disc of the centroid's weight
  double roundness = 0;       // minor / major axis of the weighted second moments (1: a circle)
  double background = 0;      // local background level (the plate)
  double noise_sigma = 0;     // the image's noise, from neighbouring-pixel differences
};

/// Finds the one target of an 8- or 16-bit grey image and measures its centroid: the image's
/// noise from the differences of horizontal neighbours (4-sigma clipped RMS); bright blobs above
/// median + half the (brightest - median) contrast (connected, 8-neighbour, at least
/// min_area_px); the local background the median of a ring just outside the blob; the centroid
/// the (level - background)-weighted mean position over the disc grown by 2 px (edge pixels count
/// by their area). Throws std::invalid_argument with the reason for no target (contrast below
/// min_contrast noise sigmas, no blob big enough), more than one, or a target touching the
/// image's border (its ring cut off).
TargetMeasurement measure_target(const cv::Mat& grey, const TargetMeasureOptions& opt = {});

/// measure_target on the image file `path`; the reason names the file.
TargetMeasurement measure_target_file(const std::string& path, const TargetMeasureOptions& opt = {});

}  // namespace dsaa::calibration
