// Intrinsic camera calibration from chessboard views (thesis 3.2.1, tables 3.4-3.5): OpenCV's
// classic and sector-based chessboard detectors, calibrateCamera (Zhang / Bouguet) and, when the
// skew is estimated, a Levenberg-Marquardt refinement on the project's own pixel law
// (vision::CameraModel: u = fx (xd + skew yd) + cx, v = fy yd + cy, plumb-bob distortion), which
// OpenCV's calibrateCamera lacks (its camera matrix has no skew term).
//
// Frames: the board frame has X along a row of inner corners (COLS of them), Y along a column
// (ROWS), Z = 0 on the board; poses are in OpenCV's camera frame (Z along the boresight), which
// is the CRF of vision::CameraModel with its axes permuted (CRF X, Y, Z = OpenCV Z, X, Y).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dsaa/vision/camera_model.hpp"

namespace dsaa::calibration {

/// A chessboard: COLS x ROWS inner corners, square side in metres.
struct Board {
  int cols = 0, rows = 0;
  double square_m = 0;
  /// Inner-corner positions on the board plane (row-major, z = 0) [m].
  std::vector<cv::Point3f> object_points() const;
};

/// Parses "9x6" (inner corners) and a square side in mm; throws std::invalid_argument naming
/// what is wrong (not COLSxROWS, fewer than 2 x 2 corners, a square side <= 0 or not finite).
Board parse_board(const std::string& cols_x_rows, double square_mm);

/// Files in a folder with an image extension OpenCV reads here (jpg, jpeg, png, tif, tiff, bmp,
/// any case), sorted by name. Throws std::invalid_argument if the folder cannot be read.
std::vector<std::string> list_images(const std::string& dir);

enum class DetectorChoice { Auto, Classic, Sector };
DetectorChoice parse_detector(const std::string& name);  // auto|classic|sector, else throws

/// One view's detection: which detectors found the full board and the corners used (the
/// classic detector's, refined by cornerSubPix, when it found the board, else the
/// sector-based detector's, which are sub-pixel already).
struct ViewDetection {
  std::string file;
  cv::Size size;
  bool classic = false;
  bool sector = false;
  std::vector<cv::Point2f> corners;  // empty: no board
  std::string used;                  // "classic", "sector" or "" (no board)
  std::string message;               // why the view is not usable ("" when it is)
  bool usable() const { return !corners.empty(); }
  std::string found_by() const;  // "classic+sector", "classic", "sector" or "none"
};

/// Runs both detectors on a grey image (which of them `choice` allows). The classic corners
/// are refined by cornerSubPix with a (2 subpix_window + 1)^2 window: 11 as OpenCV's
/// calibration sample (and its reference results), or 0 for a window kept below half the
/// smallest corner spacing (more accurate on small boards: docs/calibration.md).
constexpr int kSampleSubpixWindow = 11;
ViewDetection detect_board(const cv::Mat& gray, const Board& board,
                           DetectorChoice choice = DetectorChoice::Auto,
                           int subpix_window = kSampleSubpixWindow);
/// Reads an image file (any depth, converted to 8-bit grey) and detects the board; a file
/// OpenCV cannot read comes back unusable with the reason in `message`.
ViewDetection detect_board_file(const std::string& file, const Board& board,
                                DetectorChoice choice = DetectorChoice::Auto,
                                int subpix_window = kSampleSubpixWindow);

struct IntrinsicOptions {
  bool fix_aspect = false;    // fx = fy
  bool zero_skew = false;     // skew fixed at 0 (OpenCV's calibrateCamera alone)
  double outlier_factor = 3;  // a view whose RMS error exceeds this times the median is an outlier
  bool drop_outliers = false; // calibrate again without the outlier views (at least 3 kept)
};

struct ViewStat {
  std::string file;
  std::string detector;  // the corners used: "classic" or "sector"
  std::string found_by;  // which detectors found the board: "classic+sector", "classic", "sector"
  double rms_px = 0;     // reprojection RMS of this view (its first-pass value if dropped)
  bool outlier = false;
  bool used = true;      // false: dropped as an outlier
};

/// Intrinsics, distortion and their standard errors (1 sigma, from the residual variance and
/// the Gauss-Newton normal matrix; 0 for a fixed parameter, fy's equals fx's with fix_aspect).
struct IntrinsicResult {
  int width = 0, height = 0;
  vision::Intrinsics k{};
  vision::Distortion d{};
  vision::Intrinsics k_sigma{};
  vision::Distortion d_sigma{};
  double rms_px = 0;  // over the used views' corners
  std::vector<ViewStat> views;
  std::string solver;  // "opencv" (calibrateCamera) or "opencv+lm" (refined with the skew)
  std::vector<cv::Vec3d> rvecs, tvecs;  // calibrateCamera's pose of each used view (OpenCV frame)
  vision::CameraModel model() const;
};

/// Calibrates from the usable detections (all of one image size). Throws std::invalid_argument
/// with the reason when fewer than 3 views are usable or their sizes differ.
IntrinsicResult calibrate_intrinsics(const std::vector<ViewDetection>& views, const Board& board,
                                     const IntrinsicOptions& opt);

/// Levenberg-Marquardt over the CameraModel pixel law: all intrinsics (skew unless fixed, fy
/// tied to fx with fix_aspect) and each view's pose, started from `init` and the views' poses
/// (rvec/tvec as OpenCV). Used by calibrate_intrinsics when the skew is free; public for tests.
struct Refinement {
  vision::Intrinsics k{}, k_sigma{};
  vision::Distortion d{}, d_sigma{};
  std::vector<double> view_rms_px;
  double rms_px = 0;
  int iterations = 0;
};
Refinement refine_intrinsics(const std::vector<std::vector<cv::Point2f>>& corners,
                             const Board& board, cv::Size size, const vision::Intrinsics& k0,
                             const vision::Distortion& d0, std::vector<cv::Vec3d> rvecs,
                             std::vector<cv::Vec3d> tvecs, bool fix_aspect, bool zero_skew);

/// A camera's `model:` block as vision::CameraModel::from_config reads it (two-space indent
/// under "model:"), with its alignment as yaw/pitch/roll when `with_alignment`.
std::string model_block_yaml(const vision::CameraModel& camera, bool with_alignment);

/// The result as YAML: a `model:` block with the keys vision::CameraModel::from_config reads
/// (width_px ... k3, no alignment: add the boresight's), then `standard_errors:` and `views:`.
std::string intrinsics_yaml(const IntrinsicResult& r, const Board& board,
                            const IntrinsicOptions& opt);

}  // namespace dsaa::calibration
