// Health heartbeat: state, named counters with rates, CPU share and resident memory.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace dsaa::runtime {

/// Thread-safe named counters ("in.radar.plots", "err.checksum", ...) and gauges.
class Counters {
 public:
  void add(const std::string& name, uint64_t n = 1);
  /// A gauge: the value is set, not accumulated (e.g. "link_up" 0/1, "tracks" 3).
  void set(const std::string& name, uint64_t value);
  uint64_t get(const std::string& name) const;
  struct Entry {
    std::string name;
    uint64_t value;
    bool gauge;
  };
  std::vector<Entry> snapshot() const;

 private:
  mutable std::mutex m_;
  std::map<std::string, std::pair<uint64_t, bool>> values_;
};

enum class State { Starting, Running, Degraded, Error, Stopping };
const char* to_string(State s);

}  // namespace dsaa::runtime
