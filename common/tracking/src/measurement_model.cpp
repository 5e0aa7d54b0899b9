#include "dsaa/tracking/measurement_model.hpp"

#include <dsaa/core/frames.hpp>
#include <dsaa/core/units.hpp>

namespace dsaa::tracking {

namespace {
Vec3 rae_vec(const Vec3& v) {
  const core::Rae r = core::cartesian_to_rae(v);
  return {r.range_m, r.azimuth_rad, r.elevation_rad};
}
Mat3 dcm(const Attitude& a) { return core::m321(a.heading_rad, a.pitch_rad, a.roll_rad); }
}  // namespace

MeasVec MeasurementModel::select(const Vec3& rae) const {
  if (measures_range()) return rae;
  return rae.tail<2>();
}

MeasVec MeasurementModel::predict(const Vec3& p_ned, const Attitude& att) const {
  return select(rae_vec(dcm(att) * p_ned));
}

MeasJac3 MeasurementModel::jacobian_position(const Vec3& p_ned, const Attitude& att) const {
  const Mat3 c = dcm(att);
  const Mat3 j = core::rae_jacobian(c * p_ned) * c;
  if (measures_range()) return j;
  return j.bottomRows<2>();
}

MeasJac3 MeasurementModel::jacobian_attitude(const Vec3& p_ned, const Attitude& att) const {
  constexpr double h = 1e-6;
  Mat3 j;
  for (int k = 0; k < 3; ++k) {
    Attitude lo = att, hi = att;
    double* plo = k == 0 ? &lo.heading_rad : k == 1 ? &lo.pitch_rad : &lo.roll_rad;
    double* phi = k == 0 ? &hi.heading_rad : k == 1 ? &hi.pitch_rad : &hi.roll_rad;
    *plo -= h;
    *phi += h;
    Vec3 d = rae_vec(dcm(hi) * p_ned) - rae_vec(dcm(lo) * p_ned);
    d(1) = core::wrap_pi(d(1));
    j.col(k) = d / (2 * h);
  }
  if (measures_range()) return j;
  return j.bottomRows<2>();
}

MeasMat MeasurementModel::inflated_noise(const MeasMat& R, const Vec3& p_ned, const Attitude& att) const {
  if (att.sigma_rad.isZero()) return R;
  const MeasJac3 j = jacobian_attitude(p_ned, att);
  const Mat3 s = att.sigma_rad.array().square().matrix().asDiagonal();
  return R + j * s * j.transpose();
}

MeasVec MeasurementModel::residual(const MeasVec& z, const MeasVec& zhat) const {
  MeasVec r = z - zhat;
  const int ia = azimuth_index();
  r(ia) = core::wrap_pi(r(ia));
  return r;
}

const RadarModel& radar_model() {
  static const RadarModel m;
  return m;
}
const EoModel& eo_model() {
  static const EoModel m;
  return m;
}

Detection make_radar_detection(int64_t t_ns, double range_m, double az, double el, double sr, double sa, double se,
                               uint64_t plot_id) {
  Detection d;
  d.model = &radar_model();
  d.t_ns = t_ns;
  d.z = Vec3(range_m, az, el);
  d.R = Vec3(sr * sr, sa * sa, se * se).asDiagonal();
  d.source_id = plot_id;
  return d;
}

Detection make_eo_detection(int64_t t_ns, double az, double el, const Eigen::Matrix2d& cov, uint32_t cue,
                            uint64_t request_id) {
  Detection d;
  d.model = &eo_model();
  d.t_ns = t_ns;
  d.z = Eigen::Vector2d(az, el);
  d.R = cov;
  d.cue_track_id = cue;
  d.source_id = request_id;
  return d;
}

void radar_to_ned(const Detection& d, const Attitude& att, Vec3& p_ned, Mat3& P_ned) {
  const Mat3 c = dcm(att);
  const Vec3 p_brf = core::rae_to_cartesian({d.z(0), d.z(1), d.z(2)});
  p_ned = c.transpose() * p_brf;
  // d p_ned / d z = C^T (d p_brf / d rae) = C^T J_rae(p_brf)^-1; then add attitude: the
  // inflated R in measurement space maps through the same Jacobian.
  const Mat3 jinv = core::rae_jacobian(p_brf).inverse();
  const Mat3 g = c.transpose() * jinv;
  const MeasMat r = d.model->inflated_noise(d.R, p_ned, att);
  P_ned = g * r * g.transpose();
}

}  // namespace dsaa::tracking
