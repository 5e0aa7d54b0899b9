// libFuzzer target: HTTP requests to the GCS web monitor (services/gcs_gateway, docs/gcs.md
// "Web monitor: what is served, to whom"): the request as the server receives it, parsed by
// websocketpp's HTTP parser (the one the server runs), then the server's request rules
// (web_policy: target, file under the web root, Host, Origin).
//
// Input: the bytes of one request, as sent. Checked, for any input: the parser either yields a
// request or throws websocketpp::http::exception; an accepted target is a plain relative path —
// no empty, "." or ".." segment, no leading '.', no byte outside the name set, within the caps —
// and resolves only to a regular file strictly under the web root; a refused one has no path;
// Host/Origin parsing never crashes and is case-insensitive. The raw bytes are also checked as
// a target and as a Host header directly, so the rules see inputs the HTTP parser would refuse.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>

#include "fuzz_check.hpp"
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

#include <websocketpp/http/request.hpp>

#include "web_policy.hpp"

using namespace dsaa::gcs;
namespace fs = std::filesystem;

namespace {

bool name_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '~' || c == '-';
}

// A web root like the gateway's (files, a folder, a symlink out of it), made once per process.
fs::path g_root;

void check_target_rules(std::string_view target) {
  const TargetCheck t = check_target(target);
  if (t.refusal != Refusal::kNone) {
    FUZZ_REQUIRE(t.path.empty());
    return;
  }
  FUZZ_REQUIRE(!t.path.empty() && t.path.size() <= kMaxTargetBytes);
  size_t segments = 0;
  for (size_t start = 0; start <= t.path.size();) {
    const size_t end = std::min(t.path.find('/', start), t.path.size());
    const std::string_view seg(t.path.data() + start, end - start);
    FUZZ_REQUIRE(!seg.empty() && seg[0] != '.');
    for (char c : seg) FUZZ_REQUIRE(name_char(c));
    ++segments;
    start = end + 1;
  }
  FUZZ_REQUIRE(segments <= kMaxSegments);
  const ResolvedFile f = resolve_under(g_root, t.path);
  if (f.refusal == Refusal::kNone) {
    const std::string file = f.file.string();
    FUZZ_REQUIRE(file.size() > g_root.string().size() + 1 && file.rfind(g_root.string() + "/", 0) == 0);
    FUZZ_REQUIRE(fs::is_regular_file(f.file));
  }
}

void check_host_origin(const std::string& host, const std::string& origin_header) {
  // Host/Origin: total functions; same origin is symmetric in letter case.
  static const OriginPolicy policy({"http://gcs.example:8080"});
  const std::string origin = "http://" + host;
  std::string upper = origin;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  FUZZ_REQUIRE(policy.origin_allowed(origin, host) == policy.origin_allowed(upper, host));
  if (parse_host_header(host)) FUZZ_REQUIRE(policy.origin_allowed(origin, host));
  (void)policy.host_allowed(host, "127.0.0.1", true);
  (void)policy.host_allowed(host, "::1", true);
  (void)policy.origin_allowed(origin_header, host);
  (void)parse_origin(origin_header);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_root = fs::temp_directory_path() / ("dsaa_fuzz_gcs_http." + std::to_string(::getpid()));
  fs::create_directories(g_root / "vendor");
  for (const char* f : {"index.html", "monitor.js", "vendor/d3.min.js"}) std::ofstream(g_root / f) << "x";
  std::error_code ec;
  fs::create_symlink("/etc/hostname", g_root / "out.txt", ec);
  g_root = fs::canonical(g_root);
  std::atexit([] { fs::remove_all(g_root); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  check_target_rules(in);
  const size_t nl = in.find('\n');
  check_host_origin(std::string(in.substr(0, nl)), nl == std::string_view::npos ? "" : std::string(in.substr(nl + 1)));

  websocketpp::http::parser::request req;
  try {
    size_t used = 0;
    while (used < size && !req.ready()) {
      const size_t n = req.consume(reinterpret_cast<const char*>(data) + used, size - used);
      if (n == 0) break;
      used += n;
    }
  } catch (const websocketpp::http::exception&) {
    return 0;  // the server answers such a request with 400 before any rule runs
  }
  if (!req.ready()) return 0;
  check_target_rules(req.get_uri());
  check_host_origin(req.get_header("Host"), req.get_header("Origin"));
  (void)(req.get_method() == "GET");
  return 0;
}
