// YAML configuration into typed, validated values. Every failure names the file, the key
// (as a dotted path) and the reason, e.g.
//   deploy/config/radar_sim.yaml: key 'radar.range_sigma_m': must be > 0 (got -3)
// Keys ending in _deg are converted to radians by get_angle(); units live in key names.
//
// Strict by construction: a file whose map repeats a key, holds more than one YAML document or
// uses a non-scalar key is refused at load (with the line); integers are read exactly
// ("47100.5" or "1e20" for an int is an error, never truncated or wrapped; "017" is 17, not
// octal 15); NaN is refused for every floating-point key. Every lookup is remembered, so a
// caller can refuse the keys nothing read (unread_keys, check_all_read): a misspelt key never
// silently keeps its default.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace dsaa::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Largest config file load_file reads (a device or a huge file given as --config is refused).
constexpr std::size_t kMaxConfigBytes = 16u << 20;

class Config {
 public:
  /// Loads a YAML file; throws ConfigError naming the file on I/O or syntax errors, a folder,
  /// a file above kMaxConfigBytes, a repeated key, a second document or a non-scalar key.
  static Config load_file(const std::string& path);
  /// Parses YAML text with the same checks; `name` stands in for the file name in errors.
  static Config from_string(const std::string& yaml, const std::string& name = "<string>");

  Config(YAML::Node node, std::string file, std::string path);

  const std::string& file() const { return file_; }
  /// A path as written in this file: absolute ones as they are, relative ones against the
  /// file's folder (made absolute). "" stays "".
  std::string resolve_path(const std::string& p) const;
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
  /// An integer that must lie in [lo, hi]. A value with a fraction ("47100.5") is refused,
  /// never truncated; "1e3" and "1000.0" are 1000.
  int64_t get_int(const std::string& key, int64_t lo, int64_t hi) const;
  int64_t get_int(const std::string& key, int64_t lo, int64_t hi, int64_t fallback) const;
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

  /// Fails on any key not in `known` (catches typos that would silently use a default). The
  /// known keys present count as read (see unread_keys).
  void check_keys(const std::set<std::string>& known) const;

  /// Keys of this map that no lookup (has, get*, child, list, ...) and no check_keys has asked
  /// for, through this Config or any Config of the same document, in document order.
  std::vector<std::string> unread_keys() const;
  /// Fails on the first unread key of this map: "key 'x': not read by <reader> (misspelt?
  /// <reader> reads: a, b, c)". Call it once everything that reads this map has run.
  void check_all_read(const std::string& reader) const;

  /// Throws ConfigError "file: key 'path.key': reason".
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;
  std::string key_path(const std::string& key) const;

 private:
  struct ReadLog;
  Config(YAML::Node node, std::string file, std::string path, std::shared_ptr<ReadLog> read);
  YAML::Node lookup(const std::string& key) const;
  void mark_read(const std::string& key) const;
  /// An integer scalar: decimal digits, or a number with an integral value; nullopt otherwise.
  static std::optional<int64_t> parse_integer(const YAML::Node& n);
  [[noreturn]] void fail_value(const YAML::Node& n, const std::string& key, const std::string& want) const;

  template <typename T>
  T convert(const YAML::Node& n, const std::string& key) const {
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      const auto v = parse_integer(n);
      if (!v) fail_value(n, key, "an integer");
      // Compare in the widest types so that neither a negative value nor a huge one wraps.
      const bool fits = std::is_signed_v<T>
                            ? *v >= static_cast<int64_t>(std::numeric_limits<T>::min()) &&
                                  *v <= static_cast<int64_t>(std::numeric_limits<T>::max())
                            : *v >= 0 && static_cast<uint64_t>(*v) <= static_cast<uint64_t>(std::numeric_limits<T>::max());
      if (!fits) {
        std::ostringstream os;
        os << "must be an integer in [" << +std::numeric_limits<T>::min() << ", " << +std::numeric_limits<T>::max()
           << "] (got " << *v << ")";
        fail(key, os.str());
      }
      return static_cast<T>(*v);
    } else {
      T v;
      try {
        v = n.as<T>();
      } catch (const YAML::Exception&) {
        std::ostringstream os;
        os << "has the wrong type (got '" << (n.IsScalar() ? n.Scalar() : std::string("<non-scalar>")) << "')";
        fail(key, os.str());
      }
      if constexpr (std::is_floating_point_v<T>) {
        if (std::isnan(v)) fail(key, "is not a number (NaN)");
      }
      return v;
    }
  }

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<ReadLog> read_;
};

}  // namespace dsaa::config
