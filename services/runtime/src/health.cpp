#include "dsaa/runtime/health.hpp"

namespace dsaa::runtime {

void Counters::add(const std::string& name, uint64_t n) {
  std::lock_guard<std::mutex> l(m_);
  auto& e = values_[name];
  e.first += n;
  e.second = false;
}

void Counters::set(const std::string& name, uint64_t value) {
  std::lock_guard<std::mutex> l(m_);
  values_[name] = {value, true};
}

uint64_t Counters::get(const std::string& name) const {
  std::lock_guard<std::mutex> l(m_);
  auto it = values_.find(name);
  return it == values_.end() ? 0 : it->second.first;
}

std::vector<Counters::Entry> Counters::snapshot() const {
  std::lock_guard<std::mutex> l(m_);
  std::vector<Entry> out;
  out.reserve(values_.size());
  for (const auto& [k, v] : values_) out.push_back({k, v.first, v.second});
  return out;
}

const char* to_string(State s) {
  switch (s) {
    case State::Starting: return "STARTING";
    case State::Running: return "RUNNING";
    case State::Degraded: return "DEGRADED";
    case State::Error: return "ERROR";
    case State::Stopping: return "STOPPING";
  }
  return "?";
}

}  // namespace dsaa::runtime
