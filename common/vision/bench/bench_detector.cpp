// Detector cost (issue 3, section 5): the 150 x 100 window pipeline per technique, the same
// window through a single cv::Sobel call (the floor), the sun presence detector and a full
// 1280 x 960 frame. Prints the ratio pipeline / floor at the end. Goals: window pipeline <= 3x
// the floor and <= 0.2 ms; full frame <= 15 ms on one core.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <opencv2/imgproc.hpp>
#include <string>

#include "dsaa/vision/detector.hpp"

using namespace dsaa::vision;

namespace {

cv::Mat frame() {
  static cv::Mat img = [] {
    cv::Mat m(960, 1280, CV_8UC1, cv::Scalar(160));
    cv::Mat noise(m.size(), CV_8UC1);
    cv::RNG(1).fill(noise, cv::RNG::NORMAL, 0, 3);
    m += noise;
    cv::rectangle(m, {632, 479}, {648, 481}, cv::Scalar(60), cv::FILLED);
    cv::rectangle(m, {638, 474}, {642, 486}, cv::Scalar(60), cv::FILLED);
    return m;
  }();
  return img;
}

void BM_Floor_SingleSobel(benchmark::State& st) {
  const cv::Mat win = frame()(cv::Rect(565, 430, 150, 100));
  cv::Mat out;
  for (auto _ : st) {
    cv::Sobel(win, out, CV_16S, 1, 0, 3);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_Floor_SingleSobel);

void BM_Window(benchmark::State& st, Technique t) {
  DetectorParams p;
  p.technique = t;
  const Detector det(p);
  const CameraModel cam = CameraModel::panchromatic_default();
  const cv::Mat img = frame();
  const double sat = saturated_fraction(img, 255);  // once per frame in the service
  for (auto _ : st) {
    Detection d = det.detect(img, cam, {{640, 480}, 1500.0, 1000.0}, sat);
    benchmark::DoNotOptimize(d.azimuth_rad);
  }
}
BENCHMARK_CAPTURE(BM_Window, edge_labeling, Technique::EdgeLabeling);
BENCHMARK_CAPTURE(BM_Window, edge_labeling_rayleigh, Technique::EdgeLabelingRayleigh);
BENCHMARK_CAPTURE(BM_Window, binarization, Technique::Binarization);
BENCHMARK_CAPTURE(BM_Window, canny, Technique::Canny);
BENCHMARK_CAPTURE(BM_Window, morphological, Technique::Morphological);

void BM_SunDetector_FullFrame(benchmark::State& st) {
  const cv::Mat img = frame();
  for (auto _ : st) benchmark::DoNotOptimize(saturated_fraction(img, 255));
}
BENCHMARK(BM_SunDetector_FullFrame);

// The whole 1280 x 960 frame as the search window (sun detector included).
void BM_FullFrame_EdgeLabeling(benchmark::State& st) {
  DetectorParams p;
  p.window.width_px = 1280;
  p.window.height_px = 960;
  p.span_filter = false;
  const Detector det(p);
  const CameraModel cam = CameraModel::panchromatic_default();
  const cv::Mat img = frame();
  for (auto _ : st) {
    Detection d = det.detect(img, cam, {{639.5, 479.5}, 1500.0, 1000.0});
    benchmark::DoNotOptimize(d.azimuth_rad);
  }
}
BENCHMARK(BM_FullFrame_EdgeLabeling)->Unit(benchmark::kMillisecond);

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration || r.aggregate_name == "median")
        ns_[r.run_name.str()] = {r.GetAdjustedRealTime() * to_ns(r.time_unit), r.GetAdjustedCPUTime() * to_ns(r.time_unit)};
    ConsoleReporter::ReportRuns(runs);
  }
  void print_ratios() const {
    auto floor = ns_.find("BM_Floor_SingleSobel");
    if (floor == ns_.end()) return;
    // CPU time is the figure to read on a shared machine: wall time includes waiting for a core.
    std::printf("\nwindow pipeline / single cv::Sobel floor (floor %.2f us CPU, %.2f us wall):\n",
                floor->second.second / 1e3, floor->second.first / 1e3);
    for (const auto& [name, t] : ns_)
      if (name.rfind("BM_Window/", 0) == 0)
        std::printf("  %-26s CPU %8.2f us  ratio %5.2f   wall %8.2f us  ratio %5.2f\n", name.c_str() + 10,
                    t.second / 1e3, t.second / floor->second.second, t.first / 1e3, t.first / floor->second.first);
  }

 private:
  static double to_ns(benchmark::TimeUnit u) {
    switch (u) {
      case benchmark::kNanosecond: return 1;
      case benchmark::kMicrosecond: return 1e3;
      case benchmark::kMillisecond: return 1e6;
      default: return 1e9;
    }
  }
  std::map<std::string, std::pair<double, double>> ns_;  // wall, CPU [ns]
};

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core
  benchmark::Initialize(&argc, argv);
  RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  rep.print_ratios();
  benchmark::Shutdown();
  return 0;
}
