// Validating YAML reader: every loader of a config file goes through it.
//
// A ConfigReader wraps one mapping of a YAML file. Each Get*() names a key,
// checks its type and range, and marks it as used; Finish() then rejects every
// key nobody asked for. All errors are ConfigError with a message naming the
// file, the full key path and the value, e.g.
//   config/robot.yaml: wheel.radius_m = -0.03: must be > 0
// Config is read once at start-up, so throwing is the right failure mode here.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace occ {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Closed or open numeric range; defaults accept any finite number.
struct Range {
  double min = -1e300;
  double max = 1e300;
  bool min_open = false;  // true: value must be > min, not >= min
  bool max_open = false;
  static Range Positive() { return {0.0, 1e300, true, false}; }
  static Range NonNegative() { return {0.0, 1e300, false, false}; }
  static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
};

class ConfigReader {
 public:
  // Parses `path`; throws ConfigError if it cannot be read or is not a mapping.
  static ConfigReader FromFile(const std::string& path);
  // For tests and embedded defaults: `origin` stands in for the file name.
  static ConfigReader FromString(const std::string& yaml, const std::string& origin);
  // An already parsed document (a mapping).
  static ConfigReader FromNode(const YAML::Node& root, const std::string& origin);
  // Parses YAML text; throws ConfigError naming `origin` and the line of a syntax error.
  static YAML::Node ParseYaml(const std::string& yaml, const std::string& origin);

  bool Has(const std::string& key) const;
  double GetDouble(const std::string& key, Range range = {}) const;
  double GetDouble(const std::string& key, double fallback, Range range = {}) const;
  int64_t GetInt(const std::string& key, int64_t min, int64_t max) const;
  int64_t GetInt(const std::string& key, int64_t fallback, int64_t min, int64_t max) const;
  bool GetBool(const std::string& key) const;
  bool GetBool(const std::string& key, bool fallback) const;
  std::string GetString(const std::string& key) const;
  std::string GetString(const std::string& key, const std::string& fallback) const;
  // A string that must be one of `allowed`.
  std::string GetEnum(const std::string& key, const std::vector<std::string>& allowed,
                      const std::string& fallback) const;
  // A list of exactly `n` numbers (n = 0: any length).
  std::vector<double> GetDoubles(const std::string& key, size_t n, Range range = {}) const;
  std::vector<double> GetDoubles(const std::string& key, size_t n,
                                 const std::vector<double>& fallback, Range range = {}) const;
  // Nested mapping; its keys are checked by the child's own Finish().
  ConfigReader Child(const std::string& key) const;
  bool HasChild(const std::string& key) const;
  // A list of mappings.
  std::vector<ConfigReader> Children(const std::string& key) const;
  // Keys of this mapping in file order (for maps keyed by name).
  std::vector<std::string> Keys() const;

  // Marks `key` as read without checking it: a section that belongs to another reader
  // (e.g. the calibration file's sections for other components).
  void Ignore(const std::string& key) const;
  // Throws ConfigError naming the first key that no Get*() asked for.
  void Finish() const;

  // "file: key" prefix for messages of callers' own checks.
  [[noreturn]] void Fail(const std::string& key, const std::string& reason) const;
  const std::string& file() const { return *file_; }
  std::string PathOf(const std::string& key) const;

 private:
  ConfigReader(std::shared_ptr<const std::string> file, std::string prefix, YAML::Node node);
  YAML::Node Required(const std::string& key) const;
  void CheckRange(const std::string& key, double v, Range range) const;
  double ToDouble(const std::string& key, const YAML::Node& n) const;

  std::shared_ptr<const std::string> file_;
  std::string prefix_;  // "a.b." for nested readers
  YAML::Node node_;
  std::shared_ptr<std::set<std::string>> used_;
};

}  // namespace occ
