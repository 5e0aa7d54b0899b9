// dsaa-batch — runs encounters through the single-process chain of common/pipeline and writes one
// summary row per encounter plus an ALL row (issue 8 section 4, docs/batch.md).
//   dsaa-batch --encounters DIR --out SUMMARY.csv [--seed N] [--jobs J] [--config batch.yaml]
//              [--builtin a,b] [--encounter FILE] [--open-loop] [--no-eo] [--tracker dsaa|reference]
// Without --encounters or --builtin: the built-in chasing and quasi-frontal encounters.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include "dsaa/avoid/alerting.hpp"
#include "dsaa/core/clock.hpp"
#include "dsaa/core/stats.hpp"
#include "dsaa/pipeline/pipeline.hpp"
#include "dsaa/sim/encounter.hpp"

using namespace dsaa;

namespace {
int usage(const std::string& why) {
  std::cerr << "dsaa-batch: " << why << "\n"
            << "usage: dsaa-batch [--encounters DIR] [--builtin a,b] --out SUMMARY.csv [--seed N] [--jobs J] [--config FILE]\n"
            << "                  [--encounter FILE] [--open-loop] [--no-eo] [--tracker dsaa|reference]\n"
            << "  --encounter  one encounter file (.yaml or .daa, as the scenario service reads it); repeatable\n"
            << "  --encounters and --builtin together: the folder's encounters, then the built-in ones\n"
            << "  --open-loop  the own-ship flies its record (batch.closed_loop: false)\n"
            << "  --no-eo      radar only: no EO cue is answered (the same radar plots in open loop)\n"
            << "  --tracker    dsaa (default: fusion.yaml's tracker) or reference (the textbook\n"
            << "               constant-velocity tracker of docs/fusion.md; radar only)\n";
  return 2;
}
bool parse_u64(const std::string& s, uint64_t& v) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 19) return false;
  v = std::stoull(s);
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  std::string dir, out, cfg_path = DSAA_DEFAULT_BATCH_CONFIG;
  std::optional<uint64_t> seed;
  uint64_t jobs = 1;
  std::vector<std::string> builtins, files_given;
  bool open_loop = false, no_eo = false;
  std::string tracker = "dsaa";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= argc) return false;
      dst = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--encounters") {
      if (!value(dir)) return usage("--encounters needs a folder");
    } else if (a == "--out") {
      if (!value(out)) return usage("--out needs a file");
    } else if (a == "--builtin") {
      std::string list;
      if (!value(list)) return usage("--builtin needs a comma-separated list of built-in encounters");
      std::stringstream ss(list);
      for (std::string n; std::getline(ss, n, ',');) builtins.push_back(n);
    } else if (a == "--encounter") {
      if (!value(v)) return usage("--encounter needs a file");
      files_given.push_back(v);
    } else if (a == "--config") {
      if (!value(cfg_path)) return usage("--config needs a file");
    } else if (a == "--seed") {
      uint64_t s = 0;
      if (!value(v) || !parse_u64(v, s)) return usage("--seed needs a non-negative integer");
      seed = s;
    } else if (a == "--jobs") {
      if (!value(v) || !parse_u64(v, jobs) || jobs < 1 || jobs > 64) return usage("--jobs needs an integer in [1, 64]");
    } else if (a == "--open-loop") {
      open_loop = true;
    } else if (a == "--no-eo") {
      no_eo = true;
    } else if (a == "--tracker") {
      if (!value(tracker) || (tracker != "dsaa" && tracker != "reference"))
        return usage("--tracker needs dsaa or reference");
    } else if (a == "-h" || a == "--help") {
      usage("help");
      return 0;
    } else {
      return usage("unknown argument '" + a + "'");
    }
  }
  if (out.empty()) return usage("--out is required");

  pipeline::PipelineConfig cfg;
  std::vector<sim::Encounter> encounters;
  std::vector<std::string> problems;  // every bad file and failed encounter, reported at the end
  try {
    cfg = pipeline::load_pipeline_config(cfg_path);
    if (seed) cfg.seed = *seed;
    if (open_loop) cfg.closed_loop = false;
    if (no_eo) cfg.eo_enabled = false;
    cfg.reference_tracker = tracker == "reference";
    {  // the alerting config is checked here, and its unused DAIDALUS keys listed once
      const std::string note = avoid::unused_keys_note(avoid::load_alerting_config(cfg.avoidance.alerting_config_path),
                                                       cfg.avoidance.alerting_config_path);
      if (!note.empty()) std::cerr << "dsaa-batch: " << note << "\n";
    }
    if (dir.empty() && builtins.empty() && files_given.empty()) builtins = {"chasing", "quasi_frontal"};
    if (!dir.empty()) {
      namespace fs = std::filesystem;
      if (!fs::is_directory(dir)) return usage("--encounters '" + dir + "' is not a folder");
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && e.path().extension() == ".daa") files.push_back(e.path());
      std::sort(files.begin(), files.end());
      if (files.empty()) return usage("no .daa file in '" + dir + "'");
      for (const auto& f : files) {
        // A bad file is reported and skipped; the good ones still run (exit code 1 at the end).
        try {
          auto e = sim::encounter_from_daa(f.string());
          e.name = f.stem().string();
          encounters.push_back(std::move(e));
        } catch (const std::exception& e) {
          problems.push_back(std::string("skipped ") + e.what());
          std::cerr << "dsaa-batch: skipped " << e.what() << "\n";
        }
      }
    }
    for (const auto& n : builtins) encounters.push_back(sim::builtin_encounter(n));
    for (const auto& f : files_given) encounters.push_back(sim::load_encounter(f));  // a bad one is an error (exit 1)
  } catch (const std::exception& e) {
    std::cerr << "dsaa-batch: " << e.what() << "\n";
    return 1;
  }
  if (encounters.empty()) {
    std::cerr << "dsaa-batch: no encounter to run (" << problems.size() << " bad file(s))\n";
    return 1;
  }

  std::vector<pipeline::EncounterResult> results(encounters.size());
  std::vector<std::string> errors(encounters.size());
  std::atomic<std::size_t> next{0};
  std::mutex log_m;
  core::MonotonicClock wall;
  const int64_t t0 = wall.now_ns();
  auto worker = [&] {
    for (std::size_t i = next++; i < encounters.size(); i = next++) {
      try {
        results[i] = pipeline::run_encounter(encounters[i], cfg, pipeline::encounter_seed(cfg.seed, encounters[i].name), wall);
        std::lock_guard<std::mutex> l(log_m);
        const auto& r = results[i];
        std::fprintf(stderr, "%-22s %7.1f s simulated in %6.2f s wall (%.0fx real time, %.0f %% rendering): %zu EO requests, %zu correct, "
                     "EO error std az %.3f el %.3f deg\n",
                     r.encounter.c_str(), r.duration_s, r.wall_s, r.duration_s / std::max(r.wall_s, 1e-9),
                     100 * r.render_wall_s / std::max(r.wall_s, 1e-9), r.eo_requests,
                     r.eo_correct, pipeline::std_deg(r.eo_az_err), pipeline::std_deg(r.eo_el_err));
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
  };
  std::vector<std::thread> pool;
  const std::size_t n_threads = std::min<std::size_t>(jobs, encounters.size());
  for (std::size_t k = 0; k < n_threads; ++k) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  const double total_wall_s = core::ns_to_s(wall.now_ns() - t0);

  // An encounter that failed is reported and left out of the summary; the others are written.
  std::vector<pipeline::EncounterResult> done;
  for (std::size_t i = 0; i < encounters.size(); ++i) {
    if (errors[i].empty()) {
      done.push_back(std::move(results[i]));
    } else {
      problems.push_back("encounter " + encounters[i].name + " failed: " + errors[i]);
      std::cerr << "dsaa-batch: encounter " << encounters[i].name << ": " << errors[i] << "\n";
    }
  }
  results = std::move(done);

  std::ofstream f(out);
  if (!f) {
    std::cerr << "dsaa-batch: cannot write '" << out << "'\n";
    return 1;
  }
  f << pipeline::csv_header() << "\n";
  for (const auto& r : results) f << pipeline::csv_row(r) << "\n";
  const auto all = pipeline::combine(results);
  f << pipeline::csv_row(all, true) << "\n";
  f.close();
  if (!f) {
    std::cerr << "dsaa-batch: writing '" << out << "' failed\n";
    return 1;
  }
  std::fprintf(stderr, "ALL: EO error std az %.3f el %.3f deg over %zu correct answers\n", pipeline::std_deg(all.eo_az_err),
               pipeline::std_deg(all.eo_el_err), all.eo_az_err.size());
  if (all.nees_samples > 0) {
    // N * mean ~ chi2(6 N) for N independent consistent samples (10 Hz samples of a 1 Hz radar
    // are not independent: the band is the tightest it can be).
    const double n = double(all.nees_samples);
    const int dof = int(std::min<double>(6.0 * n, 2e9));
    std::fprintf(stderr, "ALL: firm-track NEES mean %.3f over %zu samples; 95 %% band for independent samples [%.3f, %.3f]\n",
                 all.nees_sum / n, all.nees_samples, core::chi2_quantile(0.025, dof) / n, core::chi2_quantile(0.975, dof) / n);
  }
  std::fprintf(stderr,
               "%zu encounters, %.1f s simulated: %.2f s wall with %zu job(s) (%.0fx real time overall; "
               "per encounter %.0fx single-thread)\nsummary: %s\n",
               results.size(), all.duration_s, total_wall_s, n_threads, all.duration_s / std::max(total_wall_s, 1e-9),
               all.duration_s / std::max(all.wall_s, 1e-9), out.c_str());
  if (!problems.empty()) {
    std::cerr << "dsaa-batch: " << problems.size() << " problem(s); the summary holds the " << results.size()
              << " encounter(s) that ran:\n";
    for (const auto& p : problems) std::cerr << "  " << p << "\n";
    return 1;
  }
  return 0;
}
