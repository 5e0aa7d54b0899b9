// A simulated calibration session (thesis 3.2): chessboard views drawn through a known camera
// model (its plumb-bob distortion included: every pixel's footprint is traced back through
// CameraModel::pixel_to_crf_ray onto the board plane and area-averaged), and surveyed targets
// seen through a known BRF -> CRF alignment with the errors of thesis table 3.6. The tools must
// recover the model and the alignment from these alone.
#pragma once

#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "dsaa/calibration/boresight.hpp"
#include "dsaa/calibration/intrinsics.hpp"
#include "dsaa/vision/camera_model.hpp"

namespace dsaa::calibration {

/// A board pose in OpenCV's camera frame (Z along the boresight): p_cam = r * p_board + t.
struct BoardPose {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d(0, 0, 1);
};

struct ChessboardLook {
  double black = 40, white = 215, background = 110;  // grey levels
  int margin_squares = 1;   // white border around the squares, in squares
  int supersample = 4;      // per axis, in pixels an edge crosses
  double noise_sigma = 1.5; // additive Gaussian noise [grey levels]
};

/// The 8-bit grey image of the board at `pose`, seen by `camera` (its alignment is ignored).
cv::Mat render_chessboard(const vision::CameraModel& camera, const Board& board, const BoardPose& pose,
                          const ChessboardLook& look, std::mt19937& rng);

/// A surveyed target (docs/calibration.md): a white disc of `diameter_m` centred on a black
/// square plate of side `plate_m`, facing the camera; its surveyed position is the disc's centre.
struct TargetLook {
  double diameter_m = 0.10, plate_m = 0.20;
  double disc = 215, plate = 40, background = 110;  // grey levels
  int supersample = 4;       // per axis, in pixels an edge crosses
  double noise_sigma = 1.5;  // additive Gaussian noise [grey levels]
};

/// The 8-bit grey image of a target centred at `centre_crf` [m] (CRF: X forward, Y right, Z
/// down), its plate facing the camera, drawn through the camera's lens model as
/// render_chessboard draws a board (every pixel corner of the plate's image traced back through
/// pixel_to_crf_ray onto the plate, edge pixels area-averaged, noise on every pixel).
cv::Mat render_target(const vision::CameraModel& camera, const core::Vec3& centre_crf, const TargetLook& look,
                      std::mt19937& rng);

/// `views` poses, each with the whole board (and its margin) inside the image, tilted up to
/// about 40 deg and spread over the image so the distortion is observable.
std::vector<BoardPose> chessboard_poses(const vision::CameraModel& camera, const Board& board, int views,
                                        int margin_squares, std::mt19937& rng);

/// A boresight session: `targets` surveyed targets on a plane `distance_m` ahead of the camera,
/// spread over 80 % of its field of view (target_grid), the camera at `site` with the aircraft
/// at attitude (true heading, pitch, roll); each observation with the GPS, pixel and AHRS
/// errors of `e` drawn from `rng` (GPS errors independent per observation and end). The
/// camera's alignment is the truth the targets are seen through. `truth_crf`, when given,
/// receives each observation's true target position in the CRF (for render_target).
std::vector<Observation> simulate_boresight(const vision::CameraModel& camera, const std::string& camera_id,
                                            const core::Geodetic& site, double true_heading_rad,
                                            double pitch_rad, double roll_rad, double declination_rad,
                                            double distance_m, int targets, const ErrorModel& e,
                                            std::mt19937& rng, std::vector<core::Vec3>* truth_crf = nullptr);

}  // namespace dsaa::calibration
