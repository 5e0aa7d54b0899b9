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

}  // namespace dsaa::runtime
