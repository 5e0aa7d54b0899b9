#include <time.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

#include "dsaa/runtime/process.hpp"

namespace dsaa::runtime {

std::optional<ProcSample> sample_process(pid_t pid) {
  const std::string base = "/proc/" + std::to_string(pid);
  std::ifstream stat(base + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return std::nullopt;
  // Fields after the ")" that closes the command name: state is field 3; utime 14, stime 15.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  std::ifstream statm(base + "/statm");
  unsigned long long size_pages = 0, rss_pages = 0;
  statm >> size_pages >> rss_pages;
  ProcSample s;
  const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
  s.cpu_seconds = static_cast<double>(utime + stime) / ticks;
  s.rss_bytes = rss_pages * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  s.wall_seconds = static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  return s;
}

double cpu_percent(const ProcSample& a, const ProcSample& b) {
  const double dt = b.wall_seconds - a.wall_seconds;
  if (dt <= 0) return 0.0;
  return 100.0 * (b.cpu_seconds - a.cpu_seconds) / dt;
}

void HealthRates::start(double t_s, const std::optional<ProcSample>& proc) {
  base_t_s_ = t_s;
  base_proc_ = proc;
  base_values_.clear();
}

void HealthRates::update(double t_s, const std::optional<ProcSample>& proc, const std::map<std::string, uint64_t>& counters) {
  const double dt = t_s - base_t_s_;
  if (dt < min_interval_s_) {
    for (const auto& [name, v] : counters) rates_.emplace(name, 0.0);  // new ones: 0 until the next window
    return;
  }
  if (proc && base_proc_) cpu_percent_ = runtime::cpu_percent(*base_proc_, *proc);
  for (const auto& [name, v] : counters) {
    const auto b = base_values_.find(name);
    const uint64_t before = b == base_values_.end() ? 0 : std::min(b->second, v);
    rates_[name] = static_cast<double>(v - before) / dt;
  }
  base_t_s_ = t_s;
  base_proc_ = proc;
  base_values_ = counters;
}

double HealthRates::rate_hz(const std::string& counter) const {
  const auto it = rates_.find(counter);
  return it == rates_.end() ? 0.0 : it->second;
}

}  // namespace dsaa::runtime
