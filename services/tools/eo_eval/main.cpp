// dsaa-eo-eval: the EO detector on real labelled video (issue 3, section 4; thesis table 6.1).
//
//   dsaa-eo-eval --data DIR --technique NAME|all --cue-sigma-px S --seed N --out FILE.csv
//                [--config FILE|none] [--frame-step K]
// --config defaults to deploy/config/eo_detection.yaml (blocks `detector` and `detector_thermal`);
// `--config none` runs the library defaults, which are the thesis's method as published.
//
// For every labelled frame of every clip in DIR (clips.txt, <clip>.mp4 + <clip>.csv) a cue is
// placed at the box centre displaced by a Gaussian error of sigma S px, and one empty cue whose
// window keeps clear of the box (anywhere in the image: sky, clouds, but also ground, trees and
// masts below the horizon, which make most of its false alarms). The clips carry no range, so the cue range is unknown: the far
// window (150 x 100) and the far-range threshold apply. Every technique sees the same cues.
// One CSV row per technique and clip, plus one per technique with clip ALL (airplanes only).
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
  double cue_sigma_px = 15.0;
  uint64_t seed = 1;
  int frame_step = 1;
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "dsaa-eo-eval: error: " << why << "\n"
            << "usage: dsaa-eo-eval --data DIR --technique NAME|all --cue-sigma-px S --seed N --out FILE.csv\n"
            << "                    [--config FILE|none] [--frame-step K]\n";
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
      else if (k == "--frame-step") a.frame_step = std::stoi(val());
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
  try {
    if (args.config != "none") {
      const auto c = config::Config::load_file(args.config);
      base = detector_params_from_config(c.child("detector"));
      base_thermal = base;
      if (auto t = c.optional_child("detector_thermal")) base_thermal = detector_params_from_config(*t, base);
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
  // One detector per technique and modality: each camera knows its detector through config.
  std::vector<Detector> visible, thermal;
  for (Technique t : techniques) {
    DetectorParams p = base, q = base_thermal;
    p.technique = q.technique = t;
    visible.emplace_back(p);
    thermal.emplace_back(q);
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
  out << "technique,clip,modality,target_cues,correct,missed,false_alarms,empty_cues,empty_false_alarms,"
         "mean_err_px,std_err_px,mean_time_us\n";
  auto row = [&](Technique t, const std::string& clip, const std::string& mod, const Tally& s) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s,%s,%s,%d,%d,%d,%d,%d,%d,%.3f,%.3f,%.1f\n", to_string(t), clip.c_str(),
                  mod.c_str(), s.target_cues, s.correct, s.missed, s.false_alarms, s.empty_cues,
                  s.empty_false_alarms, s.mean_err(), s.std_err(), s.mean_time_us());
    out << buf;
  };

  std::map<std::string, std::vector<Tally>> per_clip;
  std::vector<Tally> all(techniques.size());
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
    const std::vector<Detector>& detectors = modality_of(clip) == "thermal" ? thermal : visible;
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
      const Eigen::Vector2d target_cue = box.centre() + Eigen::Vector2d(err(rng), err(rng));
      const auto empty = empty_sky_cue(box, grey.cols, grey.rows, base.window.width_px, base.window.height_px,
                                       10.0, rng);
      const double sat = saturated_fraction(grey, base.saturation_level_8bit);
      for (size_t ti = 0; ti < detectors.size(); ++ti) {
        Tally& t = tally[ti];
        auto run = [&](const Eigen::Vector2d& uv) {
          const auto t0 = std::chrono::steady_clock::now();
          const Detection d = detectors[ti].detect(grey, *cam, {uv, core::kNaN, 0.0}, sat);
          t.time_sum_us += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
          ++t.timed;
          return d;
        };
        const Detection d = run(target_cue);
        ++t.target_cues;
        switch (score(d, box)) {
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
        if (empty) {
          ++t.empty_cues;
          if (score(run(*empty), std::nullopt) == Outcome::FalseAlarm) ++t.empty_false_alarms;
        }
      }
    }
    for (size_t ti = 0; ti < techniques.size(); ++ti) {
      row(techniques[ti], clip, modality_of(clip), tally[ti]);
      if (is_airplane(clip)) all[ti].add(tally[ti]);
    }
    std::fprintf(stderr, "%s done\n", clip.c_str());
  }
  for (size_t ti = 0; ti < techniques.size(); ++ti) row(techniques[ti], "ALL", "all", all[ti]);
  return 0;
}
