// The hand-over of rendered frames between a camera's render thread and its GigE device thread
// (docs/cameras.md, "Render pacing"): after the device takes a frame, the next one is rendered
// from the newest truth so that it is ready just before the device takes it (RenderPacer:
// started `lead` before the next frame is due). The device waits for a render it has not served
// up to a bound, and only then serves the previous render again (a repeat). DDS-free.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>

#include "dsaa/core/clock.hpp"
#include "dsaa/render/renderer.hpp"
#include "projection.hpp"

namespace dsaa::projector {

/// The scene every camera renders: the latest truth, or the default scene before any arrives.
class SceneSource {
 public:
  explicit SceneSource(render::Scene initial) { snap_.scene = std::move(initial); }
  struct Snapshot {
    render::Scene scene;
    double sim_time_s = std::numeric_limits<double>::quiet_NaN();
    int64_t sample_time_ns = 0;  // the truth's stamp (scenario time base); 0 = default scene
  };
  void set(render::Scene s, double sim_time_s, int64_t sample_time_ns);
  Snapshot get() const;

 private:
  mutable std::mutex m_;
  Snapshot snap_;
};

/// One rendered full frame and what it shows.
struct Rendered {
  render::RenderResult result;
  double sim_time_s = std::numeric_limits<double>::quiet_NaN();
  int64_t scene_time_ns = 0;  // stamp of the truth rendered (0 = the default scene)
  uint64_t render_index = 0;
};

class FrameHandOver {
 public:
  /// `period_s`: the device's frame period; `mono`: the monotonic clock of both threads.
  FrameHandOver(double period_s, const core::Clock& mono);

  /// Render thread: a new render (the first one before the device starts).
  void put(std::shared_ptr<const Rendered> r);
  /// Render thread: one render took this long (the pacer's lead).
  void rendered(int64_t render_ns) { pacer_.rendered(render_ns); }
  /// Render thread: waits until the newest render has been served and the next one is due to
  /// start (RenderPacer::start_ns from when the device last took a frame); false when stopping.
  bool wait_for_next();

  /// Device thread: the frame to serve, waiting up to `max_wait` for a render not served yet;
  /// `repeat` is set when it was served before. Null only when nothing was ever put.
  std::shared_ptr<const Rendered> take(std::chrono::nanoseconds max_wait, bool& repeat);

  /// Wakes and ends wait_for_next (and any waiting take).
  void stop();
  bool stopped() const;

 private:
  const core::Clock& mono_;
  RenderPacer pacer_;  // render thread only
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::shared_ptr<const Rendered> latest_;
  uint64_t served_index_ = UINT64_MAX;  // render index the device served last
  int64_t last_take_ns_ = 0;            // when the device last took a frame
  bool stop_ = false;
};

}  // namespace dsaa::projector
