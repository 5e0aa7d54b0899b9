// YAML configuration into typed, validated values. Every failure names the file, the key
// (as a dotted path) and the reason, e.g.
//   deploy/config/radar_sim.yaml: key 'radar.range_sigma_m': must be > 0 (got -3)
// Keys ending in _deg are converted to radians by get_angle(); units live in key names.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dsaa::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Config {
 public:
  /// Loads a YAML file; throws ConfigError naming the file on I/O or syntax errors.
  static Config load_file(const std::string& path);
  /// Parses YAML text; `name` stands in for the file name in errors.
  static Config from_string(const std::string& yaml, const std::string& name = "<string>");

  Config(YAML::Node node, std::string file, std::string path);

  const std::string& file() const { return file_; }
  /// Dotted key path of this node from the document root ("" for the root).
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }

  bool has(const std::string& key) const;
  /// A required map child.
  Config child(const std::string& key) const;
  std::optional<Config> optional_child(const std::string& key) const;
  /// A required sequence of maps.
  std::vector<Config> list(const std::string& key) const;
  /// Keys present in this map.
  std::vector<std::string> keys() const;

  template <typename T>
  T get(const std::string& key) const {
    const YAML::Node n = lookup(key);
    if (!n) fail(key, "is required but missing");
    return convert<T>(n, key);
  }

  template <typename T>
  T get(const std::string& key, const T& fallback) const {
    const YAML::Node n = lookup(key);
    if (!n || n.IsNull()) return fallback;
    return convert<T>(n, key);
  }

  /// A number that must lie in [lo, hi].
  double get_range(const std::string& key, double lo, double hi) const;
  double get_range(const std::string& key, double lo, double hi, double fallback) const;
  /// A number that must be > 0.
  double get_positive(const std::string& key) const;
  double get_positive(const std::string& key, double fallback) const;
  /// An angle: the key must end in _deg (converted to rad) or _rad.
  double get_angle(const std::string& key) const;
  double get_angle(const std::string& key, double fallback_rad) const;
  /// One of a fixed set of strings.
  std::string get_enum(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string get_enum(const std::string& key, const std::vector<std::string>& allowed,
                       const std::string& fallback) const;
  std::vector<double> get_numbers(const std::string& key) const;

  /// Sets a dotted key ("avoidance.mode") to a YAML value ("advisory", "2.5", "{a: 1}"),
  /// creating intermediate maps; the command line's `--set KEY=VALUE`. Throws ConfigError
  /// naming the key when the path runs through a non-map or the value is not YAML.
  void set(const std::string& dotted_key, const std::string& yaml_value);
  /// Applies "KEY=VALUE" assignments in order (ConfigError on a missing '=').
  void apply_overrides(const std::vector<std::string>& assignments);

  /// Fails on any key not in `known` (catches typos that would silently use a default).
  void check_keys(const std::set<std::string>& known) const;

  /// Throws ConfigError "file: key 'path.key': reason".
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;
  std::string key_path(const std::string& key) const;

 private:
  YAML::Node lookup(const std::string& key) const;

  template <typename T>
  T convert(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      std::ostringstream os;
      os << "has the wrong type (got '" << (n.IsScalar() ? n.Scalar() : std::string("<non-scalar>")) << "')";
      fail(key, os.str());
    }
  }

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace dsaa::config
