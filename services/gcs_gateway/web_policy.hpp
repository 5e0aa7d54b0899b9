// The web monitor's request rules, free of sockets so they can be tested and fuzzed alone:
// which request targets name a file of the web root, and which Host and Origin headers a
// request may carry. docs/gcs.md ("Web monitor: what is served, to whom") states the rules.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dsaa::gcs {

/// Why a request was refused. Each reason has its own health counter `web.refused.<name>`.
enum class Refusal : uint8_t {
  kNone,
  // The request target (check_target), answered 404.
  kTooLong,           // target longer than kMaxTargetBytes
  kNotOriginForm,     // not "/…" (absolute-form "http://…", "*", empty)
  kBadEscape,         // '%' not followed by two hex digits
  kNul,               // NUL, raw or %00
  kEncodedSeparator,  // %2F or %5C: a separator hidden from the split
  kBackslash,         // a raw '\'
  kControl,           // a control byte (< 0x20, 0x7F), raw or encoded
  kEmptySegment,      // "//" or a trailing '/'
  kDotSegment,        // "." or ".." as a segment, raw or encoded
  kHidden,            // a segment starting with '.'
  kBadName,           // a byte outside [A-Za-z0-9._~-] after decoding
  kTooDeep,           // more than kMaxSegments segments
  // The file system (resolve_under), answered 404.
  kNotFound,          // no such file (or it cannot be read)
  kOutsideRoot,       // its canonical path leaves the canonical root (a symlink out)
  kNotRegular,        // a folder, FIFO, socket or device
  // The request as a whole.
  kMethod,            // not GET (405)
  kHost,              // Host header does not name this server (403)
  kOrigin,            // WebSocket upgrade from a foreign Origin (403)
  kWsPath,            // WebSocket upgrade to anything but /ws (404)
  kCount
};
const char* refusal_name(Refusal r);

constexpr size_t kMaxTargetBytes = 1024;  // far above the page's own targets (< 20 bytes)
constexpr size_t kMaxSegments = 8;

struct TargetCheck {
  Refusal refusal = Refusal::kNone;
  /// Decoded path relative to the web root, segments joined by '/' ("index.html" for "/").
  std::string path;
};

/// Turns an HTTP request target into a path relative to the web root, or says why it is
/// refused. The query ("?…") and fragment are dropped; the path is percent-decoded exactly once
/// ("%252e" is the file name "%2e", which is a bad name); only raw '/' separate segments, and
/// every segment must be a plain name: [A-Za-z0-9._~-], not starting with '.'.
TargetCheck check_target(std::string_view target);

struct ResolvedFile {
  Refusal refusal = Refusal::kNone;
  std::filesystem::path file;  // canonical, when refusal is kNone
};

/// Resolves a path from check_target under `canonical_root` (itself canonical): the file's
/// canonical path (all symlinks followed) must lie strictly under the root and be a regular file.
ResolvedFile resolve_under(const std::filesystem::path& canonical_root, const std::string& relative);

/// Lower-cased host and explicit port of a Host header or an origin.
struct Authority {
  std::string scheme;  // "http" or "https"; empty for a Host header
  std::string host;    // lower case, IPv6 without brackets
  uint16_t port = 0;
  bool operator==(const Authority& o) const { return scheme == o.scheme && host == o.host && port == o.port; }
};

/// "host[:port]" / "[v6][:port]" (a Host header); port defaults to 80.
std::optional<Authority> parse_host_header(std::string_view host);
/// "http://host[:port]" or "https://host[:port]" (an Origin header or a configured origin; no
/// path, no user); port defaults to 80 / 443.
std::optional<Authority> parse_origin(std::string_view origin);

/// Who may talk to the monitor.
/// Host: every request's Host header must name this server: the IP address the connection
/// arrived on, "localhost" when that address is loopback, or the host of an allowed origin
/// (so a web page whose own name is re-bound to this address, DNS rebinding, gets 403).
/// Origin (WebSocket upgrades): absent = not a browser (every browser sends it on a WebSocket
/// handshake), accepted; otherwise it must be "http://" + the Host header (same origin) or one
/// of `allowed_origins`. "null" and anything unparsable are foreign.
class OriginPolicy {
 public:
  /// Throws std::invalid_argument naming the first entry that is not an origin.
  explicit OriginPolicy(const std::vector<std::string>& allowed_origins = {});
  /// `local_address`: the address the connection arrived on (IPv4 dotted, IPv6 without brackets).
  bool host_allowed(std::string_view host_header, const std::string& local_address, bool local_is_loopback) const;
  bool origin_allowed(std::string_view origin_header, std::string_view host_header) const;

 private:
  std::vector<Authority> allowed_;
};

}  // namespace dsaa::gcs
