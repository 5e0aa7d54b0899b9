#include "dsaa/tracking/track_filter.hpp"

#include <dsaa/core/units.hpp>

#include <algorithm>
#include <sstream>

namespace dsaa::tracking {

TrackFilter::TrackFilter(const GaussianState& initial, const Imm& imm, double window_s, std::size_t max_entries)
    : base_(imm.initial(initial)),
      latest_(base_),
      window_ns_(core::s_to_ns(window_s)),
      max_entries_(std::max<std::size_t>(1, max_entries)) {}

std::size_t TrackFilter::first_after(int64_t t) const {
  auto it = std::upper_bound(entries_.begin(), entries_.end(), t,
                             [](int64_t v, const Entry& e) { return v < e.det.t_ns; });
  return std::size_t(it - entries_.begin());
}

const ImmState& TrackFilter::predicted_imm(int64_t t, const Imm& imm, const NavHistory& nav) const {
  if (t <= latest_.t_ns()) return latest_;
  if (!(cache_valid_ && cache_.t_ns() == t && cache_nav_ == &nav && cache_imm_ == &imm &&
        cache_nav_ns_ == nav.newest_ns())) {
    cache_ = imm.predict(latest_, t, nav);
    cache_nav_ = &nav;
    cache_imm_ = &imm;
    cache_nav_ns_ = nav.newest_ns();
    cache_valid_ = true;
  }
  return cache_;
}

const GaussianState& TrackFilter::predicted(int64_t t, const Imm& imm, const NavHistory& nav) const {
  return predicted_imm(t, imm, nav).combined;
}

Status TrackFilter::imm_prior_at(int64_t t, const Imm& imm, const NavHistory& nav, ImmState& out) const {
  if (t >= latest_.t_ns()) {
    out = predicted_imm(t, imm, nav);
    return Status::good();
  }
  const std::size_t k = first_after(t);
  const ImmState& start = k == 0 ? base_ : entries_[k - 1].posterior;
  if (start.t_ns() > t) {
    std::ostringstream os;
    os << "measurement " << core::ns_to_s(start.t_ns() - t) << " s older than the track's history";
    return Status::bad(os.str());
  }
  out = imm.predict(start, t, nav);
  return Status::good();
}

Status TrackFilter::prior_at(int64_t t, const Imm& imm, const NavHistory& nav, GaussianState& out) const {
  if (t >= latest_.t_ns()) {
    out = predicted(t, imm, nav);
    return Status::good();
  }
  ImmState s;
  if (Status st = imm_prior_at(t, imm, nav, s); !st) return st;
  out = s.combined;
  return Status::good();
}

Innovation TrackFilter::innovate(const Detection& d, const Imm& imm, const NavHistory& nav) const {
  Innovation inn;
  GaussianState prior;
  if (Status s = prior_at(d.t_ns, imm, nav, prior); !s) { inn.reason = s.reason; return inn; }
  Attitude att;
  if (Status s = nav.attitude_at(d.t_ns, att); !s) { inn.reason = s.reason; return inn; }
  return Updater::innovate(prior, d, att);
}

Innovation TrackFilter::innovate(const Detection& d, const Imm& imm, const NavHistory& nav,
                                 const AttitudeFrame& f) const {
  if (d.t_ns >= latest_.t_ns()) {
    if (imm.size() > 1)  // the whole prediction, cached: fuse_gated at the same time reuses it
      return Updater::innovate(predicted(d.t_ns, imm, nav), d, f);
    Vec3 p;
    Mat3 pp;
    imm.predict_position(latest_, d.t_ns, nav, p, pp);
    return Updater::innovate(p, pp, d, f);
  }
  Innovation inn;
  GaussianState prior;
  if (Status s = prior_at(d.t_ns, imm, nav, prior); !s) {
    inn.reason = s.reason;
    return inn;
  }
  return Updater::innovate(prior, d, f);
}

Status TrackFilter::fuse_gated(const Detection& d, const Innovation& inn, const GaussianState& prior, const Imm& imm,
                               const NavHistory& nav) {
  if (!(inn.valid && prior.t_ns == d.t_ns && d.t_ns >= latest_.t_ns())) return fuse(d, imm, nav, nullptr);
  ImmState post;
  if (imm.size() == 1) {
    // One model: the gating innovation against `prior` is that model's (no frame needed).
    ImmState one;
    one.combined = prior;
    one.mu = latest_.mu;
    static const AttitudeFrame unused;
    if (Status s = imm.update(one, d, unused, post, &inn); !s) return s;
  } else {
    // Several: every mode innovates against its own prediction.
    Attitude att;
    if (!nav.attitude_at(d.t_ns, att)) return fuse(d, imm, nav, nullptr);
    if (Status s = imm.update(predicted_imm(d.t_ns, imm, nav), d, AttitudeFrame(att), post); !s) return s;
  }
  entries_.push_back(Entry{d, std::move(post)});
  prune();
  latest_ = entries_.back().posterior;
  changed();
  return Status::good();
}

Status TrackFilter::fuse(const Detection& d, const Imm& imm, const NavHistory& nav, const ChiSquareGate* gate,
                         Innovation* inn_out) {
  const std::size_t k = first_after(d.t_ns);
  ImmState prior;
  if (Status s = imm_prior_at(d.t_ns, imm, nav, prior); !s) return s;
  Attitude att;
  if (Status s = nav.attitude_at(d.t_ns, att); !s) return s;
  const AttitudeFrame f(att);
  Innovation inn = Updater::innovate(prior.combined, d, f);
  if (inn_out) *inn_out = inn;
  if (!inn.valid) return Status::bad(inn.reason);
  if (gate && !gate->accepts(inn)) {
    std::ostringstream os;
    os << "outside the gate (d2 " << inn.d2 << " > " << gate->threshold(int(inn.nu.size())) << ")";
    return Status::bad(os.str());
  }
  ImmState post;
  if (Status s = imm.update(prior, d, f, post, &inn); !s) return s;
  entries_.insert(entries_.begin() + std::ptrdiff_t(k), Entry{d, std::move(post)});
  // Re-run the detections after the inserted one, in time order.
  for (std::size_t j = k + 1; j < entries_.size(); ++j) {
    const Detection& dj = entries_[j].det;
    const ImmState pj = imm.predict(entries_[j - 1].posterior, dj.t_ns, nav);
    Attitude aj;
    if (!nav.attitude_at(dj.t_ns, aj)) continue;  // cannot happen: it was fused before
    ImmState uj;
    entries_[j].posterior = imm.update(pj, dj, AttitudeFrame(aj), uj) ? std::move(uj) : pj;
  }
  prune();
  latest_ = entries_.back().posterior;
  changed();
  return Status::good();
}

void TrackFilter::prune() {
  const int64_t newest = entries_.back().det.t_ns;
  while (entries_.size() > max_entries_ || (entries_.size() > 1 && entries_.front().det.t_ns < newest - window_ns_)) {
    base_ = entries_.front().posterior;
    entries_.pop_front();
  }
}

}  // namespace dsaa::tracking
