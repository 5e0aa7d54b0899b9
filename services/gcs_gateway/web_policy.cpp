#include "web_policy.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <system_error>

namespace dsaa::gcs {

namespace fs = std::filesystem;

const char* refusal_name(Refusal r) {
  switch (r) {
    case Refusal::kNone: return "none";
    case Refusal::kTooLong: return "too_long";
    case Refusal::kNotOriginForm: return "not_origin_form";
    case Refusal::kBadEscape: return "bad_escape";
    case Refusal::kNul: return "nul";
    case Refusal::kEncodedSeparator: return "encoded_separator";
    case Refusal::kBackslash: return "backslash";
    case Refusal::kControl: return "control";
    case Refusal::kEmptySegment: return "empty_segment";
    case Refusal::kDotSegment: return "dot_segment";
    case Refusal::kHidden: return "hidden";
    case Refusal::kBadName: return "bad_name";
    case Refusal::kTooDeep: return "too_deep";
    case Refusal::kNotFound: return "not_found";
    case Refusal::kOutsideRoot: return "outside_root";
    case Refusal::kNotRegular: return "not_regular";
    case Refusal::kMethod: return "method";
    case Refusal::kHost: return "host";
    case Refusal::kOrigin: return "origin";
    case Refusal::kWsPath: return "ws_path";
    case Refusal::kCount: break;
  }
  return "?";
}

namespace {
int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
bool name_char(unsigned char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '~' || c == '-';
}
bool host_char(unsigned char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '-' ||
         c == '_';
}
std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}
TargetCheck refuse(Refusal r) { return TargetCheck{r, {}}; }
}  // namespace

TargetCheck check_target(std::string_view target) {
  if (target.size() > kMaxTargetBytes) return refuse(Refusal::kTooLong);
  if (target.empty() || target[0] != '/') return refuse(Refusal::kNotOriginForm);
  target = target.substr(0, target.find_first_of("?#"));

  // Decode once. Only raw '/' separate segments, so an encoded separator is refused rather
  // than decoded into a name ("..%2f..%2fetc" is not one segment and not three).
  std::string decoded;
  decoded.reserve(target.size());
  for (size_t i = 0; i < target.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(target[i]);
    if (c == '%') {
      const int hi = i + 2 < target.size() ? hex_value(target[i + 1]) : -1;
      const int lo = hi >= 0 ? hex_value(target[i + 2]) : -1;
      if (lo < 0) return refuse(Refusal::kBadEscape);
      c = static_cast<unsigned char>(hi * 16 + lo);
      i += 2;
      if (c == '/' || c == '\\') return refuse(Refusal::kEncodedSeparator);
    } else if (c == '\\') {
      return refuse(Refusal::kBackslash);
    }
    if (c == 0) return refuse(Refusal::kNul);
    if (c < 0x20 || c == 0x7f) return refuse(Refusal::kControl);
    decoded += static_cast<char>(c);
  }
  if (decoded == "/") return TargetCheck{Refusal::kNone, "index.html"};

  // decoded starts with '/': each segment follows one separator.
  size_t segments = 0;
  for (size_t start = 1; start <= decoded.size();) {
    const size_t end = std::min(decoded.find('/', start), decoded.size());
    const std::string_view seg(decoded.data() + start, end - start);
    if (seg.empty()) return refuse(Refusal::kEmptySegment);
    if (seg == "." || seg == "..") return refuse(Refusal::kDotSegment);
    if (seg[0] == '.') return refuse(Refusal::kHidden);
    if (!std::all_of(seg.begin(), seg.end(), [](char ch) { return name_char(static_cast<unsigned char>(ch)); })) {
      return refuse(Refusal::kBadName);
    }
    if (++segments > kMaxSegments) return refuse(Refusal::kTooDeep);
    start = end + 1;
  }
  return TargetCheck{Refusal::kNone, decoded.substr(1)};
}

ResolvedFile resolve_under(const fs::path& canonical_root, const std::string& relative) {
  std::error_code ec;
  const fs::path file = fs::canonical(canonical_root / relative, ec);
  if (ec) return ResolvedFile{Refusal::kNotFound, {}};
  // Strictly under the root: the root's components are a proper prefix of the file's.
  auto f = file.begin();
  for (auto r = canonical_root.begin(); r != canonical_root.end(); ++r, ++f) {
    if (f == file.end() || *f != *r) return ResolvedFile{Refusal::kOutsideRoot, {}};
  }
  if (f == file.end()) return ResolvedFile{Refusal::kNotRegular, {}};  // the root itself
  if (!fs::is_regular_file(file, ec)) return ResolvedFile{ec ? Refusal::kNotFound : Refusal::kNotRegular, {}};
  return ResolvedFile{Refusal::kNone, file};
}

namespace {
// "host[:port]" or "[v6][:port]" with `default_port`; the host lower-cased.
std::optional<Authority> parse_authority(std::string_view s, uint16_t default_port) {
  Authority a;
  std::string_view rest;
  if (!s.empty() && s[0] == '[') {
    const size_t close = s.find(']');
    if (close == std::string_view::npos || close == 1) return std::nullopt;
    const std::string_view v6 = s.substr(1, close - 1);
    if (!std::all_of(v6.begin(), v6.end(), [](char c) { return hex_value(c) >= 0 || c == ':' || c == '.'; })) {
      return std::nullopt;
    }
    a.host = lower(v6);
    rest = s.substr(close + 1);
  } else {
    const size_t colon = s.find(':');
    const std::string_view host = s.substr(0, colon);
    if (host.empty() || !std::all_of(host.begin(), host.end(), [](char c) { return host_char(static_cast<unsigned char>(c)); })) {
      return std::nullopt;
    }
    a.host = lower(host);
    rest = colon == std::string_view::npos ? std::string_view{} : s.substr(colon);
  }
  if (rest.empty()) {
    a.port = default_port;
    return a;
  }
  if (rest[0] != ':' || rest.size() < 2 || rest.size() > 6) return std::nullopt;
  uint32_t port = 0;
  for (char c : rest.substr(1)) {
    if (c < '0' || c > '9') return std::nullopt;
    port = port * 10 + static_cast<uint32_t>(c - '0');
  }
  if (port == 0 || port > 65535) return std::nullopt;
  a.port = static_cast<uint16_t>(port);
  return a;
}
}  // namespace

std::optional<Authority> parse_host_header(std::string_view host) { return parse_authority(host, 80); }

std::optional<Authority> parse_origin(std::string_view origin) {
  const size_t sep = origin.find("://");
  if (sep == std::string_view::npos) return std::nullopt;
  const std::string scheme = lower(origin.substr(0, sep));
  if (scheme != "http" && scheme != "https") return std::nullopt;
  auto a = parse_authority(origin.substr(sep + 3), scheme == "https" ? 443 : 80);
  if (a) a->scheme = scheme;
  return a;
}

OriginPolicy::OriginPolicy(const std::vector<std::string>& allowed_origins) {
  for (const auto& o : allowed_origins) {
    auto a = parse_origin(o);
    if (!a) throw std::invalid_argument("'" + o + "' is not an origin (http[s]://host[:port], no path)");
    allowed_.push_back(*a);
  }
}

bool OriginPolicy::host_allowed(std::string_view host_header, const std::string& local_address,
                                bool local_is_loopback) const {
  const auto h = parse_host_header(host_header);
  if (!h) return false;
  if (h->host == lower(local_address) || (local_is_loopback && h->host == "localhost")) return true;
  return std::any_of(allowed_.begin(), allowed_.end(), [&](const Authority& a) { return a.host == h->host; });
}

bool OriginPolicy::origin_allowed(std::string_view origin_header, std::string_view host_header) const {
  if (origin_header.empty()) return true;  // not a browser
  const auto o = parse_origin(origin_header);
  if (!o) return false;  // "null" (sandboxed frame, file: page) or garbage
  if (std::find(allowed_.begin(), allowed_.end(), *o) != allowed_.end()) return true;
  const auto h = parse_host_header(host_header);
  return h && o->scheme == "http" && o->host == h->host && o->port == h->port;
}

}  // namespace dsaa::gcs
