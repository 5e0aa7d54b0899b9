#include "dsaa/tracking/measurement_model.hpp"

#include <dsaa/core/frames.hpp>
#include <dsaa/core/units.hpp>

#include <cmath>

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

AttitudeFrame::AttitudeFrame(const Attitude& a) : att(a) {
  // M321 = R1(roll) R2(pitch) R3(heading); differentiate each factor.
  const double ch = std::cos(a.heading_rad), sh = std::sin(a.heading_rad);
  const double cp = std::cos(a.pitch_rad), sp = std::sin(a.pitch_rad);
  const double cr = std::cos(a.roll_rad), sr = std::sin(a.roll_rad);
  Mat3 r1, r2, r3, d1, d2, d3;
  r1 << 1, 0, 0, 0, cr, sr, 0, -sr, cr;
  r2 << cp, 0, -sp, 0, 1, 0, sp, 0, cp;
  r3 << ch, sh, 0, -sh, ch, 0, 0, 0, 1;
  d1 << 0, 0, 0, 0, -sr, cr, 0, -cr, -sr;
  d2 << -sp, 0, -cp, 0, 0, 0, cp, 0, -sp;
  d3 << -sh, ch, 0, -ch, -sh, 0, 0, 0, 0;
  const Mat3 r12 = r1 * r2;
  c = r12 * r3;
  dc[0] = r12 * d3;
  dc[1] = r1 * d2 * r3;
  dc[2] = d1 * (r2 * r3);
}

MeasJac3 MeasurementModel::jacobian_attitude(const Vec3& p_ned, const Attitude& att) const {
  const AttitudeFrame f(att);
  Mat3 dv;  // d (C p) / d (heading, pitch, roll)
  for (int k = 0; k < 3; ++k) dv.col(k) = f.dc[k] * p_ned;
  const Mat3 j = core::rae_jacobian(f.c * p_ned) * dv;
  if (measures_range()) return j;
  return j.bottomRows<2>();
}

MeasMat MeasurementModel::inflated_noise(const MeasMat& R, const Vec3& p_ned, const Attitude& att) const {
  if (att.sigma_rad.isZero()) return R;
  const MeasJac3 j = jacobian_attitude(p_ned, att);
  const Mat3 s = att.sigma_rad.array().square().matrix().asDiagonal();
  return R + j * s * j.transpose();
}

void MeasurementModel::linearise(const Vec3& p_ned, const AttitudeFrame& f, const MeasMat& R, MeasVec& zhat,
                                 MeasJac3& hp, MeasMat& r_eff) const {
  const Vec3 q = f.c * p_ned;
  zhat = select(rae_vec(q));
  const Mat3 jr = core::rae_jacobian(q);
  const int n = dim();
  hp = jr.bottomRows(n) * f.c;
  if (f.att.sigma_rad.isZero()) {
    r_eff = R;
    return;
  }
  Mat3 dv;  // d (C p) / d (heading, pitch, roll), scaled by the attitude sigmas
  for (int k = 0; k < 3; ++k) dv.col(k) = (f.dc[k] * p_ned) * f.att.sigma_rad(k);
  const MeasJac3 ja = jr.bottomRows(n) * dv;
  r_eff = R + ja * ja.transpose();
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
