// One track's filter with out-of-sequence handling.
//
// Method (docs/fusion.md, "Late measurements"): the filter keeps, for a short window, every
// detection it fused with the posterior that followed it. A detection older than the newest
// fused one (typically an EO answer whose frame time precedes a radar plot already fused) is
// handled by rewinding to the posterior just before its time, fusing it there and re-running
// the later detections in time order. Predictions are exactly composable (motion models and
// own-ship input), so the result equals processing everything in time order, up to rounding.
// The estimate is an ImmState: with several motion models each entry keeps every mode and the
// mode probabilities, and the re-run repeats the IMM cycles in time order (imm.hpp).
#pragma once

#include "dsaa/tracking/imm.hpp"

#include <deque>

namespace dsaa::tracking {

class TrackFilter {
 public:
  /// `imm` gives the mode probabilities of the initial state (imm.initial()).
  TrackFilter(const GaussianState& initial, const Imm& imm, double window_s, std::size_t max_entries);

  /// Latest posterior (time of the newest fused detection, or of the initial state).
  const GaussianState& state() const { return latest_.combined; }
  /// The same with its modes and mode probabilities.
  const ImmState& imm_state() const { return latest_; }

  /// The state a detection at time t must be compared with: the prediction from the latest
  /// posterior not newer than t. Fails when t is older than the kept history.
  Status prior_at(int64_t t_ns, const Imm& imm, const NavHistory& nav, GaussianState& out) const;

  /// The latest posterior predicted to t >= state().t_ns. The last such prediction is cached
  /// (keyed by t and the navigation history's newest sample) until the filter changes, so the
  /// report, the EO cue and an EO answer at one time share one prediction.
  const GaussianState& predicted(int64_t t_ns, const Imm& imm, const NavHistory& nav) const;
  /// The same with its modes and mode probabilities.
  const ImmState& predicted_imm(int64_t t_ns, const Imm& imm, const NavHistory& nav) const;

  /// Innovation of d (any time inside the window) without changing the filter.
  Innovation innovate(const Detection& d, const Imm& imm, const NavHistory& nav) const;
  /// Innovation of d with the attitude frame at d's time precomputed. An in-sequence d is
  /// compared with the position-only prediction from the latest posterior (gating needs no
  /// more); a late one with the prior at its time.
  Innovation innovate(const Detection& d, const Imm& imm, const NavHistory& nav, const AttitudeFrame& f) const;

  /// Fuses d: rejected (status with reason) when its innovation is invalid, when no attitude is
  /// known at its time, or when `gate` is given and refuses it. `inn_out` gets the innovation
  /// against the combined prior.
  Status fuse(const Detection& d, const Imm& imm, const NavHistory& nav, const ChiSquareGate* gate,
              Innovation* inn_out = nullptr);
  /// Fuses an in-sequence detection whose innovation against this filter's combined prior was
  /// already computed (gating; `prior` is that prior); falls back to fuse() otherwise.
  Status fuse_gated(const Detection& d, const Innovation& inn, const GaussianState& prior, const Imm& imm,
                    const NavHistory& nav);

  std::size_t history_size() const { return entries_.size(); }

 private:
  struct Entry {
    Detection det;
    ImmState posterior;
  };
  std::size_t first_after(int64_t t_ns) const;
  Status imm_prior_at(int64_t t_ns, const Imm& imm, const NavHistory& nav, ImmState& out) const;
  void prune();

  void changed() { cache_valid_ = false; }

  ImmState base_;    // posterior before entries_.front()
  ImmState latest_;  // == entries_.back().posterior, or base_
  std::deque<Entry> entries_;
  int64_t window_ns_;
  std::size_t max_entries_;
  mutable ImmState cache_;  // predicted(): latest_ predicted to cache_.t_ns()
  mutable int64_t cache_nav_ns_ = 0;
  mutable const NavHistory* cache_nav_ = nullptr;
  mutable const Imm* cache_imm_ = nullptr;
  mutable bool cache_valid_ = false;
};

}  // namespace dsaa::tracking
