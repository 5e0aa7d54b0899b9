// libFuzzer target for the web monitor's request rules (optional, never run by ctest; build
// with -DDSAA_GCS_FUZZ=ON and clang, see CMakeLists.txt). Checks, for any input, that an
// accepted target is a plain relative path — no empty, "." or ".." segment, no leading '.',
// no byte outside the name set, within the caps — and that Host/Origin parsing never crashes
// and is case-insensitive.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "web_policy.hpp"

using namespace dsaa::gcs;

namespace {
void require(bool ok) {
  if (!ok) std::abort();
}
bool name_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '~' || c == '-';
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  const TargetCheck t = check_target(in);
  if (t.refusal == Refusal::kNone) {
    require(!t.path.empty() && t.path.size() <= kMaxTargetBytes);
    size_t segments = 0;
    for (size_t start = 0; start <= t.path.size();) {
      const size_t end = std::min(t.path.find('/', start), t.path.size());
      const std::string_view seg(t.path.data() + start, end - start);
      require(!seg.empty() && seg[0] != '.');
      for (char c : seg) require(name_char(c));
      ++segments;
      start = end + 1;
    }
    require(segments <= kMaxSegments);
  } else {
    require(t.path.empty());
  }
  // Host/Origin: total functions; same origin is symmetric in letter case.
  const OriginPolicy policy;
  const std::string host(in.substr(0, in.find('\n')));
  const std::string origin = "http://" + host;
  std::string upper = origin;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  require(policy.origin_allowed(origin, host) == policy.origin_allowed(upper, host));
  if (parse_host_header(host)) require(policy.origin_allowed(origin, host));
  (void)policy.host_allowed(host, "127.0.0.1", true);
  return 0;
}
