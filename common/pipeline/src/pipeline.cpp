#include "dsaa/pipeline/pipeline.hpp"
#include "dsaa/pipeline/render_frame_source.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dsaa/avoid/alerting.hpp"
#include "dsaa/config/config.hpp"
#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/evaluation/metrics.hpp"
#include "dsaa/evaluation/run_score.hpp"
#include "dsaa/render/renderer.hpp"
#include "dsaa/render/truth_scene.hpp"
#include "dsaa/sim/radar_truth.hpp"
#include "dsaa/sim/truth.hpp"
#include "dsaa/tracking/tracker.hpp"
#include "dsaa/vision/false_alarm.hpp"
#include "dsaa/vision/frame_store.hpp"
#include "dsaa/vision/horizon.hpp"
#include "dsaa/vision/search_window.hpp"

namespace dsaa::pipeline {
namespace {

evaluation::Kinematics kin(const sim::KinematicState& s) {
  evaluation::Kinematics k;
  k.position_ned_m = s.position_ned_m;
  k.velocity_ned_mps = s.velocity_ned_mps;
  k.heading_rad = s.heading_rad;
  k.pitch_rad = s.pitch_rad;
  k.roll_rad = s.roll_rad;
  return k;
}

}  // namespace

PipelineConfig load_pipeline_config(const std::string& path) {
  const auto root = config::Config::load_file(path);
  root.check_keys({"batch", "sources"});
  PipelineConfig c;
  if (auto b = root.optional_child("batch")) {
    // The scoring keys moved to the one evaluation definition (evaluation.yaml).
    for (const char* moved : {"eo_tolerance_deg", "radar_range_gate_m", "radar_angle_gate_deg", "track_gate_m"})
      if (b->has(moved))
        b->fail(moved, std::string("moved to the evaluation definition: set evaluation.") + moved +
                           " in the file of sources.evaluation (deploy/config/evaluation.yaml, read by dsaa-report too)");
    b->check_keys({"seed", "truth_rate_hz", "report_rate_hz", "camera_frame_rate_hz", "closed_loop", "scene_cameras"});
    c.seed = b->get<uint64_t>("seed", c.seed);
    c.truth_rate_hz = b->get_range("truth_rate_hz", 10, 200, c.truth_rate_hz);
    c.report_rate_hz = b->get_range("report_rate_hz", 1, 50, c.report_rate_hz);
    c.camera_frame_rate_hz = b->get_range("camera_frame_rate_hz", 1, 200, c.camera_frame_rate_hz);
    c.closed_loop = b->get<bool>("closed_loop", c.closed_loop);
  }
  // The services' own configs: the batch chain runs with exactly their settings.
  const auto src = root.child("sources");
  src.check_keys({"navigation", "radar_sim", "fusion", "eo_detection", "avoidance", "scene_projector", "evaluation"});
  auto load = [&](const std::string& key) { return config::Config::load_file(root.resolve_path(src.get<std::string>(key))); };

  c.evaluation = evaluation::load_evaluation_definition_file(root.resolve_path(src.get<std::string>("evaluation")));

  const auto nav = load("navigation").child("navigation");
  if (auto e = nav.optional_child("errors")) c.nav = sim::load_nav_errors(*e);

  const auto rs = load("radar_sim").child("radar_sim");
  if (auto r = rs.optional_child("rcs_m2")) c.rcs = sim::load_rcs_table(*r);
  if (auto m = rs.optional_child("model")) c.radar = radar::RadarModelConfig::from_config(*m);

  const auto fu = load("fusion");
  if (auto t = fu.optional_child("tracker")) c.tracker = tracking::load_tracker_config(*t);
  if (auto f = fu.optional_child("fusion")) c.report_rate_hz = f->get_range("report_rate_hz", 1, 50, c.report_rate_hz);

  const auto sp = load("scene_projector").child("projector");
  if (auto e = sp.optional_child("environment")) c.environment = render::environment_from_config(*e);
  render::validate(c.environment);

  c.avoidance = avoid::load_avoidance_service_config(load("avoidance").child("avoidance"));

  const auto eo = load("eo_detection");
  c.eo = eo::load_eo_config(eo);
  for (const auto& cam : c.eo.cameras) {
    render::SensorModel sensor;
    sensor.modality = cam.modality == eo::Modality::ThermalIr ? render::Modality::kThermal
                      : cam.modality == eo::Modality::Color   ? render::Modality::kColor
                                                              : render::Modality::kPanchromatic;
    render::validate(sensor);
    c.sensors.push_back(sensor);
  }
  // The true cameras the scenes are rendered with, each from a camera config (camera.model).
  if (auto b = root.optional_child("batch"))
    if (auto sc = b->optional_child("scene_cameras"))
      for (const auto& id : sc->keys()) {
        const auto it = std::find_if(c.eo.cameras.begin(), c.eo.cameras.end(), [&](const auto& k) { return k.id == id; });
        if (it == c.eo.cameras.end()) sc->fail(id, "is not a camera of eo_detection");
        const auto f = config::Config::load_file(root.resolve_path(sc->get<std::string>(id)));
        const auto m = vision::CameraModel::from_config(f.has("model") ? f.child("model") : f.child("camera").child("model"));
        if (m.width() != it->model.width() || m.height() != it->model.height())
          sc->fail(id, "the scene camera's " + std::to_string(m.width()) + "x" + std::to_string(m.height()) +
                           " image differs from eo_detection's " + std::to_string(it->model.width()) + "x" +
                           std::to_string(it->model.height()));
        c.scene_models.emplace(id, m);
      }
  return c;
}

uint64_t encounter_seed(uint64_t run_seed, const std::string& name) {
  uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (unsigned char ch : name) h = (h ^ ch) * 1099511628211ULL;
  return h ^ (run_seed * 0x9E3779B97F4A7C15ULL);
}

tracking::NavSample nav_sample(int64_t t_ns, const sim::NavSolution& nav) {
  return tracking::make_nav_sample(t_ns, {nav.heading_rad, nav.pitch_rad, nav.roll_rad, nav.attitude_sigma_rad},
                                   nav.accel_body_mps2, nav.position_ned_m, nav.velocity_ned_mps);
}

tracking::RadarScanInput scan_input(const radar::PlotBatch& batch) {
  tracking::RadarScanInput in;
  in.scan_id = batch.scan_id;
  in.t_ns = batch.scan_end_ns;
  for (const auto& p : batch.plots)
    in.plots.push_back({p.plot_id, p.sample_time_ns, p.range_m, p.azimuth_rad, p.elevation_rad, p.range_sigma_m,
                        p.azimuth_sigma_rad, p.elevation_sigma_rad, p.range_rate_mps, p.range_rate_sigma_mps});
  return in;
}

std::vector<avoid::TrackInput> track_inputs(const std::vector<tracking::TrackReport>& reports) {
  std::vector<avoid::TrackInput> v;
  v.reserve(reports.size());
  for (const auto& r : reports) {
    avoid::TrackInput in;
    in.id = r.id;
    in.status = r.status;
    in.rel_position_ned_m = r.state.position();
    in.rel_velocity_ned_mps = r.state.velocity();
    in.rel_covariance = r.state.P.topLeftCorner<6, 6>();
    v.push_back(in);
  }
  return v;
}

namespace {
evaluation::TrackState track_state(tracking::TrackStatus s) {
  switch (s) {
    case tracking::TrackStatus::Firm: return evaluation::TrackState::Firm;
    case tracking::TrackStatus::Coasting: return evaluation::TrackState::Coasting;
    case tracking::TrackStatus::Deleted: return evaluation::TrackState::Deleted;
    default: return evaluation::TrackState::Tentative;
  }
}

// The scored tracks of one report (the evaluation definition: FIRM only by default) as samples.
void firm_samples(const std::vector<tracking::TrackReport>& reports, double t_s, const evaluation::EvaluationDefinition& def,
                  std::vector<evaluation::TrackSample>& out) {
  for (const auto& r : reports) {
    if (!def.scored(track_state(r.status))) continue;
    evaluation::TrackSample ts;
    ts.t_s = t_s;
    ts.track_id = r.id;
    ts.firm = true;
    ts.azimuth_rad = r.azimuth_rad;
    ts.elevation_rad = r.elevation_rad;
    ts.range_m = r.range_m;
    if (r.last_eo_ns > 0) ts.last_eo_s = core::ns_to_s(r.last_eo_ns);
    for (int i = 0; i < 6; ++i) {
      ts.state_ned[i] = r.state.x(i);
      for (int j = 0; j < 6; ++j) ts.covariance_ned[6 * i + j] = r.state.P(i, j);
    }
    out.push_back(ts);
  }
}
}  // namespace

namespace {

// One encounter through the chain: the services' steps in their order at each truth step
// (docs/batch.md, "The chain"), then the score. Members are the state the steps share.
class EncounterRun {
 public:
  EncounterRun(const sim::Encounter& e, const PipelineConfig& c, uint64_t seed, const core::Clock& w)
      : enc(e), cfg(c), wall(w), wall0(w.now_ns()), engine(e), frame(e.origin), nav_model(c.nav, seed ^ 0x6E6176ULL),
        radar_model(c.radar, seed ^ 0x726164ULL),
        // The DSAA tracker, or the textbook one it is compared with (radar only: it makes no cue).
        tracker_owner(c.reference_tracker
                          ? std::unique_ptr<tracking::MultiTargetTracker>(std::make_unique<tracking::ReferenceTracker>(c.reference))
                          : std::make_unique<tracking::Tracker>(c.tracker)),
        tracker(*tracker_owner),
        avoidance(avoid::load_alerting_config(c.avoidance.alerting_config_path), c.avoidance.limits, c.avoidance.decision),
        env(environment(c, seed)), eo_cfg(c.eo), eo_proc(eo_cfg), frames(frame_source(c, eo_cfg, renderers)),
        dt(1.0 / c.truth_rate_hz), report_dt(1.0 / c.report_rate_hz), dt_ns(core::s_to_ns(dt)), next_report_s(report_dt),
        steps(static_cast<std::size_t>(std::floor(e.duration_s / dt + 1e-9))) {
    // The radar-only shadow: the same tracker on the same plots without the cameras, for the
    // EO-aided state's gain at the same instants (it makes no cue and gets no EO answer).
    if (cfg.eo_enabled && !cfg.reference_tracker) shadow = std::make_unique<tracking::Tracker>(cfg.tracker);
    res.encounter = enc.name;
    res.duration_s = enc.duration_s;
    res.min_true_sep_m = std::numeric_limits<double>::infinity();
  }

  EncounterResult run() {
    for (std::size_t k = 1; k <= steps; ++k) {
      const sim::Snapshot snap = engine.step(dt);
      const double t_s = static_cast<double>(k) * dt;
      const int64_t t_ns = static_cast<int64_t>(k) * dt_ns;
      record_truth(snap, t_s);
      const sim::NavSolution nav = navigate(snap, k, t_ns);
      sense(snap, t_s, t_ns);
      if (t_s + 1e-9 < next_report_s) continue;
      next_report_s += report_dt;
      const auto reports = report_tracks(t_s, t_ns);
      if (cfg.eo_enabled)
        for (const tracking::EoCue& cue : tracker.eo_cues(t_ns)) answer_cue(cue, nav, snap, t_s);
      avoid_step(reports, nav, snap, t_s);
    }
    return score();
  }

 private:
  static render::Environment environment(const PipelineConfig& c, uint64_t seed) {
    render::Environment env = c.environment;
    env.seed = seed ^ 0x72656EULL;  // the sun comes with the truth (render::scene_from_truth)
    return env;
  }
  // Frames rendered for the EO processor's regions only, one renderer per camera.
  static RenderFrameSource frame_source(const PipelineConfig& cfg, const eo::EoConfig& eo_cfg,
                                        std::vector<std::unique_ptr<render::Renderer>>& renderers) {
    std::vector<RenderFrameSource::Camera> source_cams;
    double keep_s = core::ns_to_s(eo_cfg.max_frame_age_ns);
    for (std::size_t i = 0; i < eo_cfg.cameras.size(); ++i) {
      const auto& cam = eo_cfg.cameras[i];
      const auto scene = cfg.scene_models.find(cam.id);
      renderers.push_back(std::make_unique<render::Renderer>(scene != cfg.scene_models.end() ? scene->second : cam.model,
                                                             cfg.sensors.at(i)));
      source_cams.push_back({renderers.back().get(), cam.thermal() ? cam.detector.saturation_level_16bit : cam.detector.saturation_level_8bit});
      keep_s = std::max(keep_s, core::ns_to_s(eo_cfg.max_frame_age_ns) + cam.detector.small_target.integration_window_s);
    }
    return RenderFrameSource(std::move(source_cams), cfg.camera_frame_rate_hz, keep_s + 0.2);
  }

  /// Truth for the evaluation and the separation figures.
  void record_truth(const sim::Snapshot& snap, double t_s) {
    evaluation::TruthFrame tf;
    tf.t_s = t_s;
    tf.ownship = kin(snap.ownship);
    for (std::size_t i = 0; i < snap.intruders.size(); ++i) {
      tf.intruders[enc.intruders[i].id] = kin(snap.intruders[i]);
      const core::Vec3 d = snap.intruders[i].position_ned_m - snap.ownship.position_ned_m;
      res.min_true_sep_m = std::min(res.min_true_sep_m, d.norm());
      if (d.head<2>().norm() < core::ft_to_m(500) && std::abs(d.z()) < core::ft_to_m(100)) res.nmac = true;
    }
    truth.push_back(std::move(tf));
  }

  /// Navigation (the navigation service: error model + solution), into the trackers and the EO
  /// processor's attitude history.
  sim::NavSolution navigate(const sim::Snapshot& snap, std::size_t k, int64_t t_ns) {
    sim::NavSolution nav = sim::form_solution(nav_model.measure(snap.ownship, k == 1 ? 0.0 : dt), frame,
                                              cfg.nav.magnetic_declination_rad);
    nav.ground_alt_m = enc.ground_alt_m;  // the navigation service's simulated terrain database
    const tracking::NavSample ns = nav_sample(t_ns, nav);
    tracker.add_nav(ns);
    if (shadow) shadow->add_nav(ns);
    eo_proc.add_attitude(t_ns, nav.heading_rad, nav.pitch_rad, nav.roll_rad);
    eo_proc.set_ground_alt_m(nav.ground_alt_m);
    return nav;
  }

  /// The simulated sensors on the truth: the cameras' scenes and the radar's scans, into the trackers.
  void sense(const sim::Snapshot& snap, double t_s, int64_t t_ns) {
    // The truth every simulated sensor sees (the scenario service's dsaa/sim/truth): the scene
    // of each camera (kept for the frames of the EO processor) and the radar's.
    sim::TruthSample truth_now = sim::truth_sample(enc, snap, frame);
    truth_now.t_ns = t_ns;
    truth_now.sim_time_s = t_s;
    if (cfg.eo_enabled) frames.add_scene(t_ns, render::scene_from_truth(truth_now, env));

    // Radar (radar_sim: truth -> scans; radar + fusion: plots -> tracker).
    uint64_t bad_intruders = 0;
    const radar::Scene rs = *sim::radar_scene(truth_now, cfg.rcs, bad_intruders);
    if (auto batch = radar_model.update(rs)) {
      ++res.radar_scans;
      const tracking::RadarScanInput in = scan_input(*batch);
      for (const auto& p : batch->plots) plots.push_back({core::ns_to_s(p.sample_time_ns), p.range_m, p.azimuth_rad, p.elevation_rad});
      tracker.process_scan(in);
      if (shadow) shadow->process_scan(in);
      if (debug) {  // every scan: each intruder's true BRF geometry and Pd, then every plot
        for (std::size_t i = 0; i < rs.targets.size(); ++i) {
          const auto g = radar::RadarModel::geometry(rs.ownship, rs.targets[i]);
          std::fprintf(stderr, "scan t %.1f intruder %u truth r %.0f az %.1f el %.1f roll %.1f pd %.2f\n", t_s,
                       rs.targets[i].id, g.rae.range_m, core::rad_to_deg(g.rae.azimuth_rad),
                       core::rad_to_deg(g.rae.elevation_rad), core::rad_to_deg(snap.ownship.roll_rad),
                       radar_model.detection_probability(g.rae.range_m, rs.targets[i].rcs_m2));
        }
        std::fprintf(stderr, "scan t %.1f plots %zu:", t_s, batch->plots.size());
        for (const auto& p : batch->plots)
          std::fprintf(stderr, " [r %.0f az %.1f el %.1f]", p.range_m, core::rad_to_deg(p.azimuth_rad),
                       core::rad_to_deg(p.elevation_rad));
        std::fprintf(stderr, "\n");
      }
    }
  }

  /// Fusion report at the report rate; the scored tracks are sampled for the evaluation.
  std::vector<tracking::TrackReport> report_tracks(double t_s, int64_t t_ns) {
    const auto reports = tracker.report(t_ns);
    firm_samples(reports, t_s, cfg.evaluation, tracks);
    if (shadow) firm_samples(shadow->report(t_ns), t_s, cfg.evaluation, shadow_tracks);
    res.firm_tracks = std::max(res.firm_tracks, static_cast<std::size_t>(tracker.counters().tracks_confirmed));
    return reports;
  }

  /// One EO cue of a firm track, answered by the eo_detection service's processor; a detection
  /// is fused.
  void answer_cue(const tracking::EoCue& cue, const sim::NavSolution& nav, const sim::Snapshot& snap, double t_s) {
    evaluation::EoRequestSample rq;
    rq.request_id = cue.request_id;
    rq.track_id = cue.track_id;
    rq.t_s = core::ns_to_s(cue.t_ns);
    rq.azimuth_rad = cue.azimuth_rad;
    rq.elevation_rad = cue.elevation_rad;
    requests.push_back(rq);
    ++res.eo_requests;

    // The own-ship geometry the fusion service sends with the request: its navigation solution.
    const eo::Request q = eo::request_from_cue(cue, enc.origin.alt_m - nav.position_ned_m.z(), nav.pitch_rad, nav.roll_rad);
    const int64_t w0 = wall.now_ns(), r0 = frames.render_ns();
    const eo::Answer ans = eo_proc.answer(q, frames);
    const int64_t processing_ns = (wall.now_ns() - w0) - (frames.render_ns() - r0);
    if (ans.detection.frames_used > 1) ++res.eo_multi_frame;
    const render::IntruderTruth* cued = region_against_truth(cue, ans);
    if (dump_dir) dump_window(ans, t_s);
    res.eo_latency_s.push_back(core::ns_to_s(processing_ns));
    if (debug) print_cue(cue, ans, cued, snap, t_s);
    record_and_fuse(cue, ans, rq.t_s);
  }

  /// The search region of an answer against the truth of the frame it was placed in (the
  /// eo_truth_in_view, eo_region_has_truth, eo_horizon_clutter_on_truth counts); the cued
  /// intruder's truth in that frame, if one is in view.
  const render::IntruderTruth* region_against_truth(const tracking::EoCue& cue, const eo::Answer& ans) {
    const vision::Detection& det = ans.detection;
    const render::IntruderTruth* cued = nullptr;
    if (ans.camera >= 0 && !det.window.empty()) {
      if (const auto* truth_px = frames.truth(static_cast<std::size_t>(ans.camera), ans.frame_time_ns)) {
        double best = eo_cfg.cameras.empty() ? 0 : 10 * core::kPi / 180;  // the cue's intruder: nearest in angle, within 10 deg
        for (const auto& it : *truth_px) {
          const double dist = std::hypot(core::angle_diff(it.azimuth_brf_rad, cue.azimuth_rad), it.elevation_brf_rad - cue.elevation_rad);
          if (it.visible && dist < best) {
            best = dist;
            cued = &it;
          }
        }
        if (cued) {
          ++res.eo_truth_in_view;
          if (det.window.contains(cued->projected_px)) {
            ++res.eo_region_has_truth;
            if (ans.status == eo::Status::HorizonClutter) ++res.eo_horizon_clutter_on_truth;
          }
        }
      }
    }
    return cued;
  }

  /// DSAA_BATCH_DUMP: the search window as a PNG.
  void dump_window(const eo::Answer& ans, double t_s) const {
    const vision::Detection& det = ans.detection;
    if (ans.camera >= 0 && !det.window.empty() && !ans.frame.image.empty()) {
      const cv::Rect r = cv::Rect(det.window.x, det.window.y, det.window.width, det.window.height) - ans.frame.origin;
      cv::Mat w8;
      cv::normalize(ans.frame.image(r & cv::Rect(0, 0, ans.frame.image.cols, ans.frame.image.rows)), w8, 0, 255, cv::NORM_MINMAX, CV_8U);
      cv::resize(w8, w8, cv::Size(), 3, 3, cv::INTER_NEAREST);
      char name[256];
      std::snprintf(name, sizeof name, "%s/%06.2f_%s_%s.png", dump_dir, t_s, ans.camera_id.c_str(), eo::to_string(ans.status));
      cv::imwrite(name, w8);
    }
  }

  /// DSAA_BATCH_DEBUG: the cue, the truth, the answer and the detector's figures on stderr.
  void print_cue(const tracking::EoCue& cue, const eo::Answer& ans, const render::IntruderTruth* cued,
                 const sim::Snapshot& snap, double t_s) const {
    const vision::Detection& det = ans.detection;
    const auto& o = snap.ownship; const auto& in = snap.intruders[0];
    const core::Vec3 rel = core::m321(o.heading_rad, o.pitch_rad, o.roll_rad) * (in.position_ned_m - o.position_ned_m);
    const auto rae = core::cartesian_to_rae(rel);
    // The true line of sight's rate in NED (what the integration's shifts must follow).
    const core::Vec3 dn = in.position_ned_m - o.position_ned_m, dv = in.velocity_ned_mps - o.velocity_ned_mps;
    const double los_rate_dps = core::rad_to_deg(dn.cross(dv).norm() / std::max(dn.squaredNorm(), 1.0));
    std::fprintf(stderr, "t %.2f cue az %.3f el %.3f r %.0f sig %.2f %.2f | truth az %.3f el %.3f r %.0f | %s az %.3f el %.3f | %s "
                 "region %d,%d %dx%d frames %d z %.1f d2 %.1f frag %d elong %.1f axis %.0f len %.1f px %.1f,%.1f | truth px %.1f,%.1f "
                 "area %.2f C_R %.2f | %s | los_rate %.3f integrated %d max_z %.1f bank %d %.1f rate_px_s %.1f,%.1f\n", t_s,
                 core::rad_to_deg(cue.azimuth_rad), core::rad_to_deg(cue.elevation_rad), cue.range_m,
                 core::rad_to_deg(cue.azimuth_sigma_rad), core::rad_to_deg(cue.elevation_sigma_rad),
                 core::rad_to_deg(rae.azimuth_rad), core::rad_to_deg(rae.elevation_rad), rae.range_m, eo::to_string(ans.status),
                 core::rad_to_deg(ans.azimuth_rad), core::rad_to_deg(ans.elevation_rad), ans.camera_id.c_str(), det.window.x,
                 det.window.y, det.window.width, det.window.height, det.frames_used, det.peak_z, det.mahalanobis2, det.horizon_fragments,
                 det.elongation, core::rad_to_deg(det.axis_rad), det.length_px, det.centroid_px.x(), det.centroid_px.y(),
                 cued ? cued->projected_px.x() : core::kNaN, cued ? cued->projected_px.y() : core::kNaN, cued ? cued->area_px : 0.0,
                 cued ? cued->contrast_transmittance : 0.0, ans.reason.c_str(), los_rate_dps, det.frames_integrated, det.integration_max_z,
                 det.rate_hypotheses, det.rate_bank_max_z, det.rate_px_s.x(), det.rate_px_s.y());
  }

  /// The answer for the evaluation; a detection into the tracker at the frame's time.
  void record_and_fuse(const tracking::EoCue& cue, const eo::Answer& ans, double cue_t_s) {
    evaluation::EoAnswerSample as;
    as.request_id = cue.request_id;
    as.t_s = ans.frame_time_ns > 0 ? core::ns_to_s(ans.frame_time_ns) : cue_t_s;
    as.detected = ans.status == eo::Status::Detected;
    as.scoreable = ans.status != eo::Status::OutOfFov && ans.status != eo::Status::BadRequest;
    as.azimuth_rad = ans.azimuth_rad;
    as.elevation_rad = ans.elevation_rad;
    as.status = eo::to_string(ans.status);
    answers.push_back(as);
    if (as.detected) {
      tracking::EoAnswerInput a;
      a.request_id = cue.request_id;
      a.track_id = cue.track_id;
      a.t_ns = ans.frame_time_ns;  // fused at the frame's time (the service's header sample time)
      a.azimuth_rad = ans.azimuth_rad;
      a.elevation_rad = ans.elevation_rad;
      a.covariance_rad2 = ans.covariance_rad2;
      if (tracker.process_eo(a)) ++res.eo_fused;
    }
  }

  /// Avoidance on the fused tracks and the navigation solution (avoidance service); closed loop,
  /// an active decision is flown.
  void avoid_step(const std::vector<tracking::TrackReport>& reports, const sim::NavSolution& nav, const sim::Snapshot& snap,
                  double t_s) {
    const auto own = avoid::own_kinematics(t_s, nav.position_ned_m, nav.velocity_ned_mps, nav.heading_rad, nav.pitch_rad,
                                           nav.roll_rad);
    const std::vector<avoid::Intruder> intruders =
        avoid::intruders_from_tracks(own, track_inputs(reports), cfg.avoidance.coasting_ok).intruders;
    const avoid::Decision d =
        avoidance.update(t_s, own, avoid::height_above_ground(nav.geodetic.alt_m, nav.ground_alt_m), intruders);
    if (d.max_alert_level > 0 && !res.first_alert_time_s) {
      res.first_alert_time_s = t_s;
      res.first_alert_level = d.max_alert_level;
    }
    res.max_alert_level = std::max(res.max_alert_level, d.max_alert_level);
    // Drop-outs against the truth geometry (avoid::threatens_well_clear).
    const bool truth_threat = truth_threatens(snap);
    print_alerts(d, truth_threat, intruders.size(), t_s);
    logic_level_before = d.max_alert_level;
    truth_threat_before = truth_threat;
    dropouts.update(d.max_alert_level, truth_threat);
    res.alert_dropouts = dropouts.count();
    if (debug) print_decision(d, intruders, t_s);
    if (cfg.closed_loop) fly(d);
  }

  /// Whether the truth geometry threatens well clear (avoid::threatens_well_clear: the corrective
  /// detector violated or predicting a violation within its alerting time) for any intruder.
  bool truth_threatens(const sim::Snapshot& snap) const {
    for (std::size_t i = 0; i < snap.intruders.size(); ++i) {
      avoid::RelativeState tr = avoid::relative_state(snap.ownship.position_ned_m, snap.ownship.velocity_ned_mps,
                                                      snap.intruders[i].position_ned_m,
                                                      snap.intruders[i].velocity_ned_mps);
      tr.own_altitude_m = enc.origin.alt_m - snap.ownship.position_ned_m.z();
      if (avoid::threatens_well_clear(avoidance.logic().assessor().config(), tr)) return true;
    }
    return false;
  }

  /// DSAA_BATCH_DEBUG: changes of the alert level or of the truth's threat; DSAA_BATCH_DEBUG_ALERTS:
  /// every threat's assessment.
  void print_alerts(const avoid::Decision& d, bool truth_threat, std::size_t tracks_in, double t_s) const {
    if (debug && (d.max_alert_level != logic_level_before || truth_threat != truth_threat_before))
      std::fprintf(stderr, "t %.2f alert level %d, truth threatens well clear %d, %zu tracks\n", t_s,
                   d.max_alert_level, truth_threat ? 1 : 0, tracks_in);
    if (std::getenv("DSAA_BATCH_DEBUG_ALERTS"))
      for (const auto& th : d.threats)
        std::fprintf(stderr, "t %.2f id %llu raw %d level %d ttv %.1f hsep %.0f vsep %.0f tcpa %.1f dcpa %.0f serr %.0f verr %.1f szerr %.0f vzerr %.1f truth %d\n",
                     t_s, static_cast<unsigned long long>(th.id), th.assessment.raw_alert_level, th.assessment.alert_level,
                     th.assessment.time_to_violation_s.value_or(-1), th.assessment.hsep_m, th.assessment.vsep_m,
                     th.assessment.tcpa_s, th.assessment.dcpa_m, th.assessment.sum.s_err_m, th.assessment.sum.v_err_mps,
                     th.assessment.sum.sz_err_m, th.assessment.sum.vz_err_mps, truth_threat ? 1 : 0);
  }

  /// DSAA_BATCH_DEBUG: the first intruder's track sigmas every 2 s and every change of decision.
  void print_decision(const avoid::Decision& d, const std::vector<avoid::Intruder>& intruders, double t_s) const {
    if (!intruders.empty() && std::fmod(t_s + 1e-6, 2.0) < 0.1) {
      const auto& P = intruders[0].covariance;
      std::fprintf(stderr, "t %.2f track sig pos %.0f %.0f %.0f m vel %.1f %.1f %.1f m/s\n", t_s,
                   std::sqrt(P(0, 0)), std::sqrt(P(1, 1)), std::sqrt(P(2, 2)), std::sqrt(P(3, 3)),
                   std::sqrt(P(4, 4)), std::sqrt(P(5, 5)));
    }
    if (d.changed)
      std::fprintf(stderr, "t %.2f avoid level %d %s | track %.1f deg fpa %.1f deg speed %.1f m/s\n", t_s,
                   d.max_alert_level, d.reason.c_str(), core::rad_to_deg(d.reference.track_rad),
                   core::rad_to_deg(d.reference.flight_path_rad), d.reference.speed_mps);
  }

  /// Closed loop: an active decision is flown (ScenarioEngine::command), its end released.
  void fly(const avoid::Decision& d) {
    if (d.active && (d.changed || !commanded)) {
      engine.command(d.reference);
      commanded = true;
    } else if (!d.active && commanded) {
      engine.release();
      commanded = false;
    }
  }

  /// Scoring against truth (common/evaluation: the definition dsaa-report uses).
  EncounterResult score() {
    evaluation::RunSamples run;
    run.truth = std::move(truth);
    run.plots = std::move(plots);
    run.tracks = std::move(tracks);
    run.radar_only_tracks = std::move(shadow_tracks);
    run.eo_requests = std::move(requests);
    run.eo_answers = std::move(answers);
    const evaluation::RunScore sc = evaluation::score_run(std::move(run), cfg.evaluation);
    res.eo_correct = sc.eo.correct;
    res.eo_missed = sc.eo.missed;
    res.eo_false_alarms = sc.eo.false_alarms;
    res.first_eo_detection_range_m = sc.eo.first_detection_range_m;
    res.eo_scored_3km = sc.eo_scored_near;
    res.eo_correct_3km = sc.eo_correct_near;
    res.eo_false_3km = sc.eo_false_near;
    errors(sc.eo.correct_angles, res.eo_az_err, res.eo_el_err);
    errors(sc.radar.useful, res.radar_az_err, res.radar_el_err);
    if (debug) {
      double sa = 0, se = 0;
      for (double v : res.radar_az_err) sa += v;
      for (double v : res.radar_el_err) se += v;
      std::fprintf(stderr, "radar plots %zu mean az err %.3f el err %.3f deg\n", res.radar_az_err.size(),
                   core::rad_to_deg(sa / res.radar_az_err.size()), core::rad_to_deg(se / res.radar_el_err.size()));
    }
    const evaluation::TrackAccuracy& ta = sc.tracks;
    errors(ta.angles, res.fused_az_err, res.fused_el_err);
    errors(ta.eo_aided_angles, res.fused_eo_aided_az_err, res.fused_eo_aided_el_err);
    const auto sq = [](const evaluation::ErrorStats& e) { return static_cast<double>(e.n) * e.rms * e.rms; };
    res.track_samples = ta.position_error_m.n;
    res.track_pos_sq_sum_m2 = sq(ta.position_error_m);
    res.track_vel_sq_sum_m2ps2 = sq(ta.velocity_error_mps);
    res.nees_samples = ta.nees.n;
    res.nees_sum = static_cast<double>(ta.nees.n) * ta.nees.mean;
    res.eo_aided_nees_samples = ta.eo_aided_nees.n;
    res.eo_aided_nees_sum = static_cast<double>(ta.eo_aided_nees.n) * ta.eo_aided_nees.mean;
    if (const auto& pa = sc.eo_aided_vs_radar_only) {
      res.eo_aided_pairs = pa->pairs;
      res.eo_aided_pos_sq_sum_m2 = sq(pa->fused_position_m);
      res.eo_aided_vel_sq_sum_m2ps2 = sq(pa->fused_velocity_mps);
      res.radar_only_pos_sq_sum_m2 = sq(pa->radar_only_position_m);
      res.radar_only_vel_sq_sum_m2ps2 = sq(pa->radar_only_velocity_mps);
    }
    if (!std::isfinite(res.min_true_sep_m)) res.min_true_sep_m = core::kNaN;
    res.wall_s = core::ns_to_s(wall.now_ns() - wall0);
    res.render_wall_s = core::ns_to_s(frames.render_ns());
    if (debug)
      std::fprintf(stderr, "rendering: %llu regions, %.1f Mpx, %.2f s\n", static_cast<unsigned long long>(frames.renders()),
                   1e-6 * static_cast<double>(frames.rendered_px()), res.render_wall_s);
    return res;
  }

  // Measured minus truth of angle samples [rad]: azimuth wrapped, elevation.
  static void errors(const std::vector<evaluation::AngleSample>& v, std::vector<double>& az, std::vector<double>& el) {
    for (const auto& a : v) {
      az.push_back(core::angle_diff(a.azimuth_rad, a.truth_azimuth_rad));
      el.push_back(a.elevation_rad - a.truth_elevation_rad);
    }
  }

  const sim::Encounter& enc;
  const PipelineConfig& cfg;
  const core::Clock& wall;
  const int64_t wall0;
  // Diagnostics (docs/batch.md), read once: every cue on stderr, every search window as a PNG.
  const bool debug = std::getenv("DSAA_BATCH_DEBUG") != nullptr;
  const char* const dump_dir = std::getenv("DSAA_BATCH_DUMP");
  EncounterResult res;
  sim::ScenarioEngine engine;
  const core::LocalNed frame;
  sim::NavErrorModel nav_model;
  radar::RadarModel radar_model;
  const std::unique_ptr<tracking::MultiTargetTracker> tracker_owner;
  tracking::MultiTargetTracker& tracker;
  std::unique_ptr<tracking::Tracker> shadow;
  avoid::AvoidanceStep avoidance;
  const render::Environment env;
  const eo::EoConfig eo_cfg;
  eo::Processor eo_proc;
  std::vector<std::unique_ptr<render::Renderer>> renderers;  // before frames, which points into them
  RenderFrameSource frames;
  std::vector<evaluation::TruthFrame> truth;
  std::vector<evaluation::RadarPlotSample> plots;
  std::vector<evaluation::TrackSample> tracks, shadow_tracks;
  std::vector<evaluation::EoRequestSample> requests;
  std::vector<evaluation::EoAnswerSample> answers;
  const double dt, report_dt;
  const int64_t dt_ns;
  double next_report_s;
  bool commanded = false;
  avoid::AlertDropoutCounter dropouts;
  int logic_level_before = 0;
  bool truth_threat_before = false;
  const std::size_t steps;
};

}  // namespace

EncounterResult run_encounter(const sim::Encounter& enc, const PipelineConfig& cfg, uint64_t seed,
                              const core::Clock& wall) {
  return EncounterRun(enc, cfg, seed, wall).run();
}

double std_deg(const std::vector<double>& v) {
  if (v.size() < 2) return core::kNaN;
  return core::rad_to_deg(evaluation::error_stats(v).std);
}

EncounterResult combine(const std::vector<EncounterResult>& rs) {
  EncounterResult a;
  a.encounter = "ALL";
  a.min_true_sep_m = core::kNaN;
  auto cat = [](std::vector<double>& to, const std::vector<double>& from) { to.insert(to.end(), from.begin(), from.end()); };
  int nmacs = 0;
  for (const auto& r : rs) {
    a.duration_s += r.duration_s;
    a.eo_requests += r.eo_requests;
    a.eo_correct += r.eo_correct;
    a.eo_missed += r.eo_missed;
    a.eo_false_alarms += r.eo_false_alarms;
    a.radar_scans += r.radar_scans;
    a.firm_tracks += r.firm_tracks;
    a.eo_fused += r.eo_fused;
    if (r.first_eo_detection_range_m &&
        (!a.first_eo_detection_range_m || *r.first_eo_detection_range_m > *a.first_eo_detection_range_m))
      a.first_eo_detection_range_m = r.first_eo_detection_range_m;
    cat(a.radar_az_err, r.radar_az_err);
    cat(a.radar_el_err, r.radar_el_err);
    cat(a.fused_az_err, r.fused_az_err);
    cat(a.fused_el_err, r.fused_el_err);
    cat(a.eo_az_err, r.eo_az_err);
    cat(a.eo_el_err, r.eo_el_err);
    cat(a.eo_latency_s, r.eo_latency_s);
    cat(a.fused_eo_aided_az_err, r.fused_eo_aided_az_err);
    cat(a.fused_eo_aided_el_err, r.fused_eo_aided_el_err);
    a.track_samples += r.track_samples;
    a.track_pos_sq_sum_m2 += r.track_pos_sq_sum_m2;
    a.track_vel_sq_sum_m2ps2 += r.track_vel_sq_sum_m2ps2;
    a.nees_samples += r.nees_samples;
    a.nees_sum += r.nees_sum;
    a.eo_aided_pairs += r.eo_aided_pairs;
    a.eo_aided_pos_sq_sum_m2 += r.eo_aided_pos_sq_sum_m2;
    a.eo_aided_vel_sq_sum_m2ps2 += r.eo_aided_vel_sq_sum_m2ps2;
    a.radar_only_pos_sq_sum_m2 += r.radar_only_pos_sq_sum_m2;
    a.radar_only_vel_sq_sum_m2ps2 += r.radar_only_vel_sq_sum_m2ps2;
    a.eo_aided_nees_samples += r.eo_aided_nees_samples;
    a.eo_aided_nees_sum += r.eo_aided_nees_sum;
    a.eo_truth_in_view += r.eo_truth_in_view;
    a.eo_region_has_truth += r.eo_region_has_truth;
    a.eo_horizon_clutter_on_truth += r.eo_horizon_clutter_on_truth;
    a.eo_scored_3km += r.eo_scored_3km;
    a.eo_correct_3km += r.eo_correct_3km;
    a.eo_false_3km += r.eo_false_3km;
    a.eo_multi_frame += r.eo_multi_frame;
    if (std::isfinite(r.min_true_sep_m) && !(a.min_true_sep_m <= r.min_true_sep_m)) a.min_true_sep_m = r.min_true_sep_m;
    a.first_alert_level = std::max(a.first_alert_level, r.first_alert_level);
    a.max_alert_level = std::max(a.max_alert_level, r.max_alert_level);
    a.alert_dropouts += r.alert_dropouts;
    nmacs += r.nmac ? 1 : 0;
    a.wall_s += r.wall_s;
    a.render_wall_s += r.render_wall_s;
  }
  a.nmac = nmacs > 0;
  a.nmac_count = static_cast<std::size_t>(nmacs);
  return a;
}

std::string csv_header() {
  return "encounter,duration_s,eo_requests,eo_correct,eo_missed,eo_false_alarms,first_eo_detection_range_m,"
         "radar_az_err_std_deg,radar_el_err_std_deg,fused_az_err_std_deg,fused_el_err_std_deg,eo_latency_p99_ms,"
         "min_true_sep_m,first_alert_time_s,first_alert_level,nmac,"
         "fused_eo_aided_az_err_std_deg,fused_eo_aided_el_err_std_deg,track_pos_rmse_m,track_vel_rmse_mps,track_nees_mean,"
         "eo_truth_in_view,eo_region_has_truth_pct,eo_horizon_clutter_on_truth_pct,eo_scored_3km,eo_correct_3km_pct,"
         "eo_false_3km_pct,eo_multi_frame,eo_aided_pairs,eo_aided_pos_rmse_m,eo_aided_vel_rmse_mps,"
         "radar_only_paired_pos_rmse_m,radar_only_paired_vel_rmse_mps,eo_aided_nees_mean,alert_dropouts";
}

std::string csv_row(const EncounterResult& r, bool all_row) {
  std::ostringstream o;
  auto num = [&](double v, int prec) {
    o << ',';
    if (std::isfinite(v)) {
      o.setf(std::ios::fixed);
      o.precision(prec);
      o << v;
    }
  };
  o << r.encounter;
  num(r.duration_s, 2);
  o << ',' << r.eo_requests << ',' << r.eo_correct << ',' << r.eo_missed << ',' << r.eo_false_alarms;
  num(r.first_eo_detection_range_m.value_or(core::kNaN), 1);
  num(std_deg(r.radar_az_err), 4);
  num(std_deg(r.radar_el_err), 4);
  num(std_deg(r.fused_az_err), 4);
  num(std_deg(r.fused_el_err), 4);
  num(r.eo_latency_s.empty() ? core::kNaN : 1e3 * evaluation::latency_stats(r.eo_latency_s).p99, 3);
  num(r.min_true_sep_m, 1);
  num(all_row ? core::kNaN : r.first_alert_time_s.value_or(core::kNaN), 2);
  o << ',' << r.first_alert_level;
  o << ',' << (all_row ? r.nmac_count : (r.nmac ? std::size_t{1} : std::size_t{0}));
  num(std_deg(r.fused_eo_aided_az_err), 4);
  num(std_deg(r.fused_eo_aided_el_err), 4);
  const auto root_mean = [](double sum, std::size_t n) { return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : core::kNaN; };
  num(root_mean(r.track_pos_sq_sum_m2, r.track_samples), 2);
  num(root_mean(r.track_vel_sq_sum_m2ps2, r.track_samples), 3);
  num(r.nees_samples > 0 ? r.nees_sum / static_cast<double>(r.nees_samples) : core::kNaN, 3);
  const auto pct = [](std::size_t k, std::size_t n) { return n > 0 ? 100.0 * static_cast<double>(k) / static_cast<double>(n) : core::kNaN; };
  o << ',' << r.eo_truth_in_view;
  num(pct(r.eo_region_has_truth, r.eo_truth_in_view), 2);
  num(pct(r.eo_horizon_clutter_on_truth, r.eo_region_has_truth), 2);
  o << ',' << r.eo_scored_3km;
  num(pct(r.eo_correct_3km, r.eo_scored_3km), 2);
  num(pct(r.eo_false_3km, r.eo_scored_3km), 2);
  o << ',' << r.eo_multi_frame;
  o << ',' << r.eo_aided_pairs;
  num(root_mean(r.eo_aided_pos_sq_sum_m2, r.eo_aided_pairs), 2);
  num(root_mean(r.eo_aided_vel_sq_sum_m2ps2, r.eo_aided_pairs), 3);
  num(root_mean(r.radar_only_pos_sq_sum_m2, r.eo_aided_pairs), 2);
  num(root_mean(r.radar_only_vel_sq_sum_m2ps2, r.eo_aided_pairs), 3);
  num(r.eo_aided_nees_samples > 0 ? r.eo_aided_nees_sum / static_cast<double>(r.eo_aided_nees_samples) : core::kNaN, 3);
  o << ',' << r.alert_dropouts;
  return o.str();
}

}  // namespace dsaa::pipeline
