#include "dsaa/config/config.hpp"

#include <cmath>
#include <fstream>

#include "dsaa/core/units.hpp"

namespace dsaa::config {

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace

Config Config::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  try {
    return Config(YAML::LoadFile(path), path, "");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

Config Config::from_string(const std::string& yaml, const std::string& name) {
  try {
    return Config(YAML::Load(yaml), name, "");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

Config::Config(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

void Config::set(const std::string& dotted_key, const std::string& yaml_value) {
  if (dotted_key.empty() || dotted_key.front() == '.' || dotted_key.back() == '.' ||
      dotted_key.find("..") != std::string::npos)
    throw ConfigError(file_ + ": override key '" + dotted_key + "' is not a dotted key path");
  YAML::Node value;
  try {
    value = YAML::Load(yaml_value);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file_ + ": override '" + dotted_key + "=" + yaml_value + "': value is not YAML: " + e.msg);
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

YAML::Node Config::lookup(const std::string& key) const {
  if (!node_.IsMap()) return YAML::Node();
  return node_[key];
}

bool Config::has(const std::string& key) const {
  const YAML::Node n = lookup(key);
  return n && !n.IsNull();
}

Config Config::child(const std::string& key) const {
  const YAML::Node n = lookup(key);
  if (!n) fail(key, "is required but missing");
  if (!n.IsMap()) fail(key, "must be a map");
  return Config(n, file_, key_path(key));
}

std::optional<Config> Config::optional_child(const std::string& key) const {
  const YAML::Node n = lookup(key);
  if (!n || n.IsNull()) return std::nullopt;
  if (!n.IsMap()) fail(key, "must be a map");
  return Config(n, file_, key_path(key));
}

std::vector<Config> Config::list(const std::string& key) const {
  const YAML::Node n = lookup(key);
  if (!n) fail(key, "is required but missing");
  if (!n.IsSequence()) fail(key, "must be a list");
  std::vector<Config> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.emplace_back(n[i], file_, key_path(key) + "[" + std::to_string(i) + "]");
  return out;
}

std::vector<std::string> Config::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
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
}

}  // namespace dsaa::config
