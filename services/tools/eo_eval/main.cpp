// dsaa-eo-eval: the EO detector on real labelled video (issue 3 section 4, issue 13 section 3;
// thesis table 6.1).
//
//   dsaa-eo-eval --data DIR --technique NAME|all --cue-sigma-px S --seed N --out FILE.csv
//                [--config FILE|none] [--clip-config FILE|none] [--frame-step K] [--cues FILE.csv]
// --config defaults to deploy/config/eo_detection.yaml (blocks `detector` and `detector_thermal`);
// `--config none` runs the library defaults, which are the thesis's method as published.
// --clip-config (default services/tools/eo_eval/clip_cameras.yaml) holds what is known of a
// clip's camera, as a `detector` block over the modality's (the system's cameras[].detector):
// the on-screen display burned into IR_AIRPLANE_065. It applies only with --config.
//
// For every labelled frame of every clip in DIR (clips.txt, <clip>.mp4 + <clip>.csv) a target cue
// is placed at the box centre displaced by a Gaussian error of sigma S px per axis, and one empty
// cue whose searched region keeps clear of the box (anywhere in the image: sky, clouds, but also
// ground, trees and masts below the horizon). Each cue is what the system gives the detector
// (vision::evaluation_cue): the region from vision::search_region with the cue's pixel covariance
// S^2 I and, in the covariance region mode, that covariance for the Mahalanobis candidate choice;
// in the thesis-window mode the 150 x 100 window and the largest/strongest edge. The clips carry
// no range, so the cue range is unknown (far threshold, range-free span bounds). Every technique
// sees the same cues. One CSV row per technique and clip, then per technique the airplane clips
// summed: ALL/all, ALL/visible, ALL/thermal, ALL_ODD/all (odd positions of clips.txt: the tuning
// half) and ALL_EVEN/all (even positions: the reported half). --cues writes one row per cue.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <string>
#include <vector>

#include "dsaa/core/units.hpp"
#include "dsaa/vision/evaluation.hpp"

using namespace dsaa;
using namespace dsaa::vision;

namespace {

struct Args {
  std::string data, technique = "all", out, config = DSAA_DEPLOY_DIR "/config/eo_detection.yaml";
  std::string clip_config = DSAA_EO_EVAL_DIR "/clip_cameras.yaml";
  double cue_sigma_px = 15.0;
  uint64_t seed = 1;
  int frame_step = 1;
  std::string cues;  // per-cue CSV, empty: none
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "dsaa-eo-eval: error: " << why << "\n"
            << "usage: dsaa-eo-eval --data DIR --technique NAME|all --cue-sigma-px S --seed N --out FILE.csv\n"
            << "                    [--config FILE|none] [--clip-config FILE|none] [--frame-step K] [--cues FILE.csv]\n";
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) usage(k + " needs a value");
      return argv[++i];
    };
    try {
      if (k == "--data") a.data = val();
      else if (k == "--technique") a.technique = val();
      else if (k == "--cue-sigma-px") a.cue_sigma_px = std::stod(val());
      else if (k == "--seed") a.seed = std::stoull(val());
      else if (k == "--out") a.out = val();
      else if (k == "--config") a.config = val();
      else if (k == "--clip-config") a.clip_config = val();
      else if (k == "--frame-step") a.frame_step = std::stoi(val());
      else if (k == "--cues") a.cues = val();
      else usage("unknown option " + k);
    } catch (const std::logic_error&) {
      usage("bad value for " + k);
    }
  }
  if (a.data.empty()) usage("--data is required");
  if (a.out.empty()) usage("--out is required");
  if (!(a.cue_sigma_px >= 0) || !std::isfinite(a.cue_sigma_px)) usage("--cue-sigma-px must be >= 0");
  if (a.frame_step < 1) usage("--frame-step must be >= 1");
  return a;
}

std::string modality_of(const std::string& clip) { return clip.rfind("IR_", 0) == 0 ? "thermal" : "visible"; }
bool is_airplane(const std::string& clip) { return clip.find("_AIRPLANE_") != std::string::npos; }

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  DetectorParams base, base_thermal;
  std::optional<config::Config> clip_cameras;  // per clip: a detector block over the modality's
  try {
    if (args.config != "none") {
      const auto c = config::Config::load_file(args.config);
      base = detector_params_from_config(c.child("detector"));
      base_thermal = base;
      if (auto t = c.optional_child("detector_thermal")) base_thermal = detector_params_from_config(*t, base);
      if (args.clip_config != "none") clip_cameras = config::Config::load_file(args.clip_config);
    }
  } catch (const std::exception& e) {
    usage(e.what());
  }
  std::vector<Technique> techniques;
  if (args.technique == "all") {
    techniques = all_techniques();
  } else if (auto t = technique_from_string(args.technique)) {
    techniques.push_back(*t);
  } else {
    usage("unknown technique '" + args.technique + "'");
  }

  std::vector<std::string> clips;
  {
    std::ifstream in(args.data + "/clips.txt");
    if (!in) usage("cannot read " + args.data + "/clips.txt");
    for (std::string l; std::getline(in, l);)
      if (!l.empty() && l[0] != '#') clips.push_back(l.substr(0, l.find_last_not_of(" \r\t") + 1));
  }
  std::ofstream out(args.out);
  if (!out) usage("cannot write " + args.out);
  std::ofstream cues_out;
  if (!args.cues.empty()) {
    cues_out.open(args.cues);
    if (!cues_out) usage("cannot write " + args.cues);
    cues_out << "technique,clip,frame,cue,cue_u,cue_v,region_x,region_y,region_w,region_h,status,outcome,"
                "centroid_u,centroid_v,blob_pixels,extent_px,blob_count,clutter_fraction,reason\n";
  }
  const char* region_mode = base.region.mode == RegionMode::Covariance ? "covariance" : "thesis_window";
  out << "technique,clip,modality,target_cues,correct,missed,false_alarms,empty_cues,empty_false_alarms,"
         "mean_err_px,std_err_px,mean_time_us,cue_sigma_px,region_mode,mean_region_area_px,"
         "mean_empty_region_area_px\n";
  auto row = [&](Technique t, const std::string& clip, const std::string& mod, const Tally& s) {
    char buf[640];
    std::snprintf(buf, sizeof buf, "%s,%s,%s,%d,%d,%d,%d,%d,%d,%.3f,%.3f,%.1f,%g,%s,%.0f,%.0f\n", to_string(t),
                  clip.c_str(), mod.c_str(), s.target_cues, s.correct, s.missed, s.false_alarms, s.empty_cues,
                  s.empty_false_alarms, s.mean_err(), s.std_err(), s.mean_time_us(), args.cue_sigma_px, region_mode,
                  s.mean_region_area_px(), s.mean_empty_region_area_px());
    out << buf;
  };
  auto cue_row = [&](Technique t, const std::string& clip, size_t frame, const char* kind, const Cue& c,
                     const Detection& d, Outcome o) {
    static const char* outcomes[] = {"correct", "missed", "false_alarm", "correct_rejection"};
    std::string why = d.reason;
    for (char& ch : why)
      if (ch == ',' || ch == '"' || ch == '\n') ch = ';';
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s,%s,%zu,%s,%.2f,%.2f,%d,%d,%d,%d,%s,%s,%.2f,%.2f,%d,%.0f,%d,%.3f,", to_string(t),
                  clip.c_str(), frame, kind, c.uv.x(), c.uv.y(), d.window.x, d.window.y, d.window.width,
                  d.window.height, to_string(d.status), outcomes[static_cast<int>(o)], d.centroid_px.x(),
                  d.centroid_px.y(), d.blob_pixels, d.blob_extent_px, d.blob_count, d.clutter_fraction);
    cues_out << buf << why << "\n";
  };

  // Airplane totals: ALL over every modality, then per modality, then the two halves of the list.
  enum Total { kAll, kVisible, kThermal, kOdd, kEven, kTotals };
  std::vector<std::vector<Tally>> totals(kTotals, std::vector<Tally>(techniques.size()));
  for (size_t ci = 0; ci < clips.size(); ++ci) {
    const std::string& clip = clips[ci];
    std::vector<std::optional<Box>> boxes;
    try {
      boxes = read_box_csv(args.data + "/" + clip + ".csv");
    } catch (const std::exception& e) {
      std::cerr << "dsaa-eo-eval: error: " << e.what() << "\n";
      return 2;
    }
    cv::VideoCapture cap(args.data + "/" + clip + ".mp4");
    if (!cap.isOpened()) {
      std::cerr << "dsaa-eo-eval: error: cannot decode " << clip << ".mp4\n";
      return 2;
    }
    std::mt19937_64 rng(args.seed * 1000003ULL + ci);
    std::normal_distribution<double> err(0.0, args.cue_sigma_px);
    std::vector<Tally> tally(techniques.size());
    const bool is_thermal = modality_of(clip) == "thermal";
    // The clip's camera: the modality's detector with what the clip config knows of it; one
    // detector per technique (the region keys are the same for every technique).
    DetectorParams params = is_thermal ? base_thermal : base;
    try {
      if (clip_cameras && clip_cameras->has(clip)) params = detector_params_from_config(clip_cameras->child(clip), params);
    } catch (const std::exception& e) {
      usage(e.what());
    }
    std::vector<Detector> detectors;
    for (Technique t : techniques) {
      DetectorParams p = params;
      p.technique = t;
      detectors.emplace_back(p);
    }
    std::unique_ptr<CameraModel> cam;
    cv::Mat frame, grey;
    for (size_t fi = 0; fi < boxes.size() && cap.read(frame); ++fi) {
      if (fi % args.frame_step != 0 || !boxes[fi]) continue;
      if (frame.channels() == 3) cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
      else grey = frame;
      if (!cam) {
        // Pinhole camera of the clip's size; the dataset's cameras have about 24 deg horizontal FOV.
        const double fov_h = core::deg_to_rad(24.0);
        const double fov_v = 2 * std::atan(std::tan(fov_h / 2) * grey.rows / grey.cols);
        cam = std::make_unique<CameraModel>(CameraModel::from_fov(grey.cols, grey.rows, fov_h, fov_v));
      }
      const Box& box = *boxes[fi];
      const Eigen::Vector2d target_uv = box.centre() + Eigen::Vector2d(err(rng), err(rng));
      const Cue target = evaluation_cue(params, *cam, target_uv, args.cue_sigma_px);
      const auto empty = empty_evaluation_cue(params, *cam, box, args.cue_sigma_px, 10.0, rng);
      const double sat = saturated_fraction(grey, params.saturation_level_8bit);
      for (size_t ti = 0; ti < detectors.size(); ++ti) {
        Tally& t = tally[ti];
        auto run = [&](const Cue& cue) {
          Detection d;
          if (cue.region.empty()) {  // the cue's region lies outside the image: nothing to search
            d.status = DetectionStatus::OutOfImage;
            d.reason = "search region outside the image";
            return d;
          }
          const auto t0 = std::chrono::steady_clock::now();
          d = detectors[ti].detect(grey, *cam, cue, sat);
          t.time_sum_us += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
          ++t.timed;
          return d;
        };
        const Detection d = run(target);
        ++t.target_cues;
        t.region_area_sum_px += double(target.region.width) * target.region.height;
        const Outcome o = score(d, box);
        switch (o) {
          case Outcome::Correct: {
            ++t.correct;
            const double e = (d.centroid_px - box.centre()).norm();
            t.err_sum += e;
            t.err_sq_sum += e * e;
            break;
          }
          case Outcome::Missed: ++t.missed; break;
          default: ++t.false_alarms; break;
        }
        if (cues_out.is_open()) cue_row(techniques[ti], clip, fi, "target", target, d, o);
        if (empty) {
          ++t.empty_cues;
          t.empty_region_area_sum_px += double(empty->region.width) * empty->region.height;
          const Detection de = run(*empty);
          const Outcome oe = score(de, std::nullopt);
          if (oe == Outcome::FalseAlarm) ++t.empty_false_alarms;
          if (cues_out.is_open()) cue_row(techniques[ti], clip, fi, "empty", *empty, de, oe);
        }
      }
    }
    for (size_t ti = 0; ti < techniques.size(); ++ti) {
      row(techniques[ti], clip, modality_of(clip), tally[ti]);
      if (!is_airplane(clip)) continue;
      totals[kAll][ti].add(tally[ti]);
      totals[is_thermal ? kThermal : kVisible][ti].add(tally[ti]);
      totals[ci % 2 == 0 ? kOdd : kEven][ti].add(tally[ti]);  // position ci + 1 in clips.txt
    }
    std::fprintf(stderr, "%s done\n", clip.c_str());
  }
  for (size_t ti = 0; ti < techniques.size(); ++ti) {
    row(techniques[ti], "ALL", "all", totals[kAll][ti]);
    row(techniques[ti], "ALL", "visible", totals[kVisible][ti]);
    row(techniques[ti], "ALL", "thermal", totals[kThermal][ti]);
    row(techniques[ti], "ALL_ODD", "all", totals[kOdd][ti]);
    row(techniques[ti], "ALL_EVEN", "all", totals[kEven][ti]);
  }
  return 0;
}
