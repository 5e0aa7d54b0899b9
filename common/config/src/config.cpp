#include "dsaa/config/config.hpp"

#include <yaml-cpp/eventhandler.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>

#include "dsaa/core/units.hpp"

namespace dsaa::config {

struct Config::ReadLog {
  std::mutex m;
  std::set<std::string> paths;  // dotted key paths asked for
};

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Walks the parser's events (aliases are not expanded, so a "billion laughs" document costs
// its own size) and refuses what yaml-cpp would load silently: a key repeated in one map
// (yaml-cpp keeps both and every lookup finds the first), a non-scalar key, a second document
// (LoadFile ignores it).
class StrictnessCheck : public YAML::EventHandler {
 public:
  explicit StrictnessCheck(std::string name) : name_(std::move(name)) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) fail(mark, "a second YAML document ('---'): a config file holds one");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { value(mark, nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { value(mark, nullptr); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& v) override {
    value(mark, &v);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Level {
    bool map = false;
    bool expect_key = true;           // maps alternate key, value
    std::string path;                 // dotted path of this container
    std::string key;                  // maps: the key whose value comes next
    std::map<std::string, int> keys;  // maps: key -> line of its first appearance
    std::size_t index = 0;            // sequences: next element
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& reason) const {
    throw ConfigError(name_ + ": line " + std::to_string(mark.line + 1) + ": " + reason);
  }
  std::string child_path() const {
    if (stack_.empty()) return "";
    const Level& l = stack_.back();
    if (l.map) return l.path.empty() ? l.key : l.path + "." + l.key;
    return l.path + "[" + std::to_string(l.index) + "]";
  }
  // The parent container has one more complete element.
  void advance() {
    if (stack_.empty()) return;
    Level& l = stack_.back();
    if (l.map) l.expect_key = !l.expect_key;
    else ++l.index;
  }
  // A scalar, null or alias: a key when the enclosing map expects one.
  void value(const YAML::Mark& mark, const std::string* scalar) {
    if (!stack_.empty() && stack_.back().map && stack_.back().expect_key) {
      Level& l = stack_.back();
      if (!scalar) fail(mark, "a key of '" + (l.path.empty() ? std::string("<root>") : l.path) +
                                  "' is null or an alias: keys must be plain names");
      const auto [it, fresh] = l.keys.emplace(*scalar, mark.line + 1);
      if (!fresh) {
        fail(mark, "key '" + (l.path.empty() ? *scalar : l.path + "." + *scalar) + "' appears twice (first at line " +
                       std::to_string(it->second) + ")");
      }
      l.key = *scalar;
    }
    advance();
  }
  void open(const YAML::Mark& mark, bool map) {
    if (!stack_.empty() && stack_.back().map && stack_.back().expect_key)
      fail(mark, std::string("a ") + (map ? "map" : "list") + " used as a key: keys must be plain names");
    Level l;
    l.map = map;
    l.path = child_path();
    stack_.push_back(std::move(l));
  }
  void close() {
    stack_.pop_back();
    advance();
  }

  std::string name_;
  int documents_ = 0;
  std::vector<Level> stack_;
};

YAML::Node parse_strict(const std::string& yaml, const std::string& name) {
  try {
    {
      std::istringstream in(yaml);
      YAML::Parser parser(in);
      StrictnessCheck check(name);
      while (parser.HandleNextDocument(check)) {
      }
    }
    return YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ": YAML error: " + e.msg);
  }
}
}  // namespace

Config Config::load_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw ConfigError(path + ": cannot open file (it does not exist)");
  if (fs::is_directory(st)) throw ConfigError(path + ": is a folder, not a YAML file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxConfigBytes)
      throw ConfigError(path + ": larger than " + std::to_string(kMaxConfigBytes >> 20) + " MiB: not a config file");
  }
  if (in.bad()) throw ConfigError(path + ": read error");
  return from_string(text, path);
}

Config Config::from_string(const std::string& yaml, const std::string& name) {
  YAML::Node root = parse_strict(yaml, name);
  if (root.IsDefined() && !root.IsNull() && !root.IsMap())
    throw ConfigError(name + ": the document must be a map of keys (it is a " + (root.IsSequence() ? "list" : "single value") +
                      ")");
  return Config(root, name, "");
}

Config::Config(YAML::Node node, std::string file, std::string path)
    : Config(std::move(node), std::move(file), std::move(path), std::make_shared<ReadLog>()) {}

Config::Config(YAML::Node node, std::string file, std::string path, std::shared_ptr<ReadLog> read)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), read_(std::move(read)) {}

void Config::set(const std::string& dotted_key, const std::string& yaml_value) {
  if (dotted_key.empty() || dotted_key.front() == '.' || dotted_key.back() == '.' ||
      dotted_key.find("..") != std::string::npos)
    throw ConfigError(file_ + ": override key '" + dotted_key + "' is not a dotted key path");
  YAML::Node value;
  try {
    value = parse_strict(yaml_value, "override");
  } catch (const ConfigError& e) {
    throw ConfigError(file_ + ": override '" + dotted_key + "=" + yaml_value + "': value is not YAML: " + e.what());
  }
  if (!node_.IsMap() && !node_.IsNull())
    throw ConfigError(file_ + ": override '" + dotted_key + "': the document is not a map");
  YAML::Node cur = node_;
  std::string done;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted_key.find('.', start);
    const std::string part = dotted_key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (dot == std::string::npos) {
      cur[part] = value;
      return;
    }
    done += (done.empty() ? "" : ".") + part;
    YAML::Node next = cur[part];
    if (next.IsDefined() && !next.IsNull() && !next.IsMap())
      throw ConfigError(file_ + ": override '" + dotted_key + "': '" + done + "' is not a map");
    if (!next.IsDefined() || next.IsNull()) {
      cur[part] = YAML::Node(YAML::NodeType::Map);
      next = cur[part];
    }
    cur.reset(next);
    start = dot + 1;
  }
}

void Config::apply_overrides(const std::vector<std::string>& assignments) {
  for (const std::string& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(file_ + ": override '" + a + "' is not KEY=VALUE");
    set(a.substr(0, eq), a.substr(eq + 1));
  }
}

std::string Config::key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void Config::fail(const std::string& key, const std::string& reason) const {
  throw ConfigError(file_ + ": key '" + key_path(key) + "': " + reason);
}

void Config::fail_value(const YAML::Node& n, const std::string& key, const std::string& want) const {
  fail(key, "must be " + want + " (got '" + (n.IsScalar() ? n.Scalar() : std::string("<non-scalar>")) + "')");
}

void Config::mark_read(const std::string& key) const {
  std::lock_guard<std::mutex> l(read_->m);
  read_->paths.insert(key_path(key));
}

YAML::Node Config::lookup(const std::string& key) const {
  mark_read(key);
  if (!node_.IsMap()) return YAML::Node();
  return node_[key];
}

std::optional<int64_t> Config::parse_integer(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  const std::string& s = n.Scalar();
  // Decimal digits are read exactly (beyond 2^53 too), "0x.." as hexadecimal.
  std::size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  const bool hex = s.size() > i + 2 && s[i] == '0' && (s[i + 1] == 'x' || s[i + 1] == 'X');
  const std::size_t digits = hex ? i + 2 : i;
  const char* set = hex ? "0123456789abcdefABCDEF" : "0123456789";
  if (s.size() > digits && s.find_first_not_of(set, digits) == std::string::npos) {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, hex ? 16 : 10);
    if (errno == ERANGE || end != s.c_str() + s.size()) return std::nullopt;
    return static_cast<int64_t>(v);
  }
  // Otherwise a number whose value is an integer ("1e3", "1000.0"), exactly representable.
  double d = 0;
  try {
    d = n.as<double>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
  constexpr double kExact = 9007199254740992.0;  // 2^53
  if (!std::isfinite(d) || d != std::floor(d) || std::abs(d) > kExact) return std::nullopt;
  return static_cast<int64_t>(d);
}

bool Config::has(const std::string& key) const {
  const YAML::Node n = lookup(key);
  return n && !n.IsNull();
}

Config Config::child(const std::string& key) const {
  const YAML::Node n = lookup(key);
  if (!n) fail(key, "is required but missing");
  if (!n.IsMap()) fail(key, "must be a map");
  return Config(n, file_, key_path(key), read_);
}

std::optional<Config> Config::optional_child(const std::string& key) const {
  const YAML::Node n = lookup(key);
  if (!n || n.IsNull()) return std::nullopt;
  if (!n.IsMap()) fail(key, "must be a map");
  return Config(n, file_, key_path(key), read_);
}

std::vector<Config> Config::list(const std::string& key) const {
  const YAML::Node n = lookup(key);
  if (!n) fail(key, "is required but missing");
  if (!n.IsSequence()) fail(key, "must be a list");
  std::vector<Config> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.emplace_back(Config(n[i], file_, key_path(key) + "[" + std::to_string(i) + "]", read_));
  return out;
}

std::string Config::resolve_path(const std::string& p) const {
  namespace fs = std::filesystem;
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::absolute(fs::path(file_)).parent_path() / p).lexically_normal().string();
}

std::vector<std::string> Config::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  // Keys are plain scalars (from_string refuses others); a node built in code may differ.
  for (const auto& kv : node_) out.push_back(kv.first.IsScalar() ? kv.first.Scalar() : std::string("<non-scalar>"));
  return out;
}

double Config::get_range(const std::string& key, double lo, double hi) const {
  const double v = get<double>(key);
  if (!std::isfinite(v) || v < lo || v > hi) fail(key, "must be in [" + num(lo) + ", " + num(hi) + "] (got " + num(v) + ")");
  return v;
}

double Config::get_range(const std::string& key, double lo, double hi, double fallback) const {
  return has(key) ? get_range(key, lo, hi) : fallback;
}

int64_t Config::get_int(const std::string& key, int64_t lo, int64_t hi) const {
  const YAML::Node n = lookup(key);
  if (!n) fail(key, "is required but missing");
  const auto v = parse_integer(n);
  if (!v) fail_value(n, key, "an integer");
  if (*v < lo || *v > hi)
    fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + std::to_string(*v) + ")");
  return *v;
}

int64_t Config::get_int(const std::string& key, int64_t lo, int64_t hi, int64_t fallback) const {
  return has(key) ? get_int(key, lo, hi) : fallback;
}

double Config::get_positive(const std::string& key) const {
  const double v = get<double>(key);
  if (!std::isfinite(v) || v <= 0) fail(key, "must be > 0 (got " + num(v) + ")");
  return v;
}

double Config::get_positive(const std::string& key, double fallback) const {
  return has(key) ? get_positive(key) : fallback;
}

double Config::get_angle(const std::string& key) const {
  const double v = get<double>(key);
  if (!std::isfinite(v)) fail(key, "must be a finite number");
  if (ends_with(key, "_deg")) return core::deg_to_rad(v);
  if (ends_with(key, "_rad")) return v;
  fail(key, "an angle key must end in _deg or _rad");
}

double Config::get_angle(const std::string& key, double fallback_rad) const {
  return has(key) ? get_angle(key) : fallback_rad;
}

std::string Config::get_enum(const std::string& key, const std::vector<std::string>& allowed) const {
  const auto v = get<std::string>(key);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "must be one of {" + list + "} (got '" + v + "')");
}

std::string Config::get_enum(const std::string& key, const std::vector<std::string>& allowed,
                             const std::string& fallback) const {
  return has(key) ? get_enum(key, allowed) : fallback;
}

std::vector<double> Config::get_numbers(const std::string& key) const {
  const YAML::Node n = lookup(key);
  if (!n) fail(key, "is required but missing");
  if (!n.IsSequence()) fail(key, "must be a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    try {
      out.push_back(n[i].as<double>());
    } catch (const YAML::Exception&) {
      fail(key, "element " + std::to_string(i) + " is not a number");
    }
    if (!std::isfinite(out.back())) fail(key, "element " + std::to_string(i) + " is not finite");
  }
  return out;
}

void Config::check_keys(const std::set<std::string>& known) const {
  for (const auto& k : keys())
    if (!known.count(k)) fail(k, "unknown key (misspelt?)");
  for (const auto& k : keys()) mark_read(k);
}

std::vector<std::string> Config::unread_keys() const {
  std::vector<std::string> out;
  std::lock_guard<std::mutex> l(read_->m);
  for (const auto& k : keys())
    if (!read_->paths.count(key_path(k))) out.push_back(k);
  return out;
}

void Config::check_all_read(const std::string& reader) const {
  const auto unread = unread_keys();
  if (unread.empty()) return;
  // The keys of this map something asked for (present or not): what the reader knows.
  std::string asked;
  {
    const std::string prefix = path_.empty() ? "" : path_ + ".";
    std::lock_guard<std::mutex> l(read_->m);
    for (const auto& p : read_->paths) {
      if (p.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string k = p.substr(prefix.size());
      if (k.find_first_of(".[") == std::string::npos) asked += (asked.empty() ? "" : ", ") + k;
    }
  }
  fail(unread.front(), "not read by " + reader + " (misspelt? here it reads " +
                           (asked.empty() ? std::string("no key") : asked) + ")");
}

}  // namespace dsaa::config
