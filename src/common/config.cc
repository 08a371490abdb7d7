#include "common/config.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace occ {
namespace {

std::string Show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "(null)";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

ConfigReader::ConfigReader(std::shared_ptr<const std::string> file, std::string prefix,
                           YAML::Node node)
    : file_(std::move(file)),
      prefix_(std::move(prefix)),
      node_(std::move(node)),
      used_(std::make_shared<std::set<std::string>>()) {}

ConfigReader ConfigReader::FromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return FromString(buffer.str(), path);
}

YAML::Node ConfigReader::ParseYaml(const std::string& yaml, const std::string& origin) {
  try {
    return YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                      ": " + e.msg);
  }
}

ConfigReader ConfigReader::FromString(const std::string& yaml, const std::string& origin) {
  return FromNode(ParseYaml(yaml, origin), origin);
}

ConfigReader ConfigReader::FromNode(const YAML::Node& root, const std::string& origin) {
  if (!root.IsMap()) throw ConfigError(origin + ": top level must be a mapping of keys");
  return ConfigReader(std::make_shared<const std::string>(origin), "", root);
}

std::string ConfigReader::PathOf(const std::string& key) const { return prefix_ + key; }

void ConfigReader::Fail(const std::string& key, const std::string& reason) const {
  throw ConfigError(*file_ + ": " + PathOf(key) + ": " + reason);
}

void ConfigReader::Ignore(const std::string& key) const { used_->insert(key); }

bool ConfigReader::Has(const std::string& key) const {
  used_->insert(key);
  return node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node ConfigReader::Required(const std::string& key) const {
  used_->insert(key);
  YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing required key");
  return n;
}

double ConfigReader::ToDouble(const std::string& key, const YAML::Node& n) const {
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
    Fail(key, "value '" + Show(n) + "' is not a number");
  }
  if (!std::isfinite(v)) Fail(key, "value '" + Show(n) + "' is not finite");
  return v;
}

void ConfigReader::CheckRange(const std::string& key, double v, Range r) const {
  const bool low = r.min_open ? !(v > r.min) : !(v >= r.min);
  const bool high = r.max_open ? !(v < r.max) : !(v <= r.max);
  if (!low && !high) return;
  std::string bound;
  if (low) bound = std::string(r.min_open ? "> " : ">= ") + FormatNumber(r.min);
  if (high) bound = std::string(r.max_open ? "< " : "<= ") + FormatNumber(r.max);
  Fail(key, "value " + FormatNumber(v) + " is out of range (must be " + bound + ")");
}

double ConfigReader::GetDouble(const std::string& key, Range range) const {
  const double v = ToDouble(key, Required(key));
  CheckRange(key, v, range);
  return v;
}

double ConfigReader::GetDouble(const std::string& key, double fallback, Range range) const {
  return Has(key) ? GetDouble(key, range) : fallback;
}

int64_t ConfigReader::GetInt(const std::string& key, int64_t min, int64_t max) const {
  const YAML::Node n = Required(key);
  int64_t v = 0;
  if (!n.IsScalar() || !YAML::convert<int64_t>::decode(n, v)) {
    Fail(key, "value '" + Show(n) + "' is not an integer");
  }
  if (v < min || v > max) {
    Fail(key, "value " + std::to_string(v) + " is out of range [" + std::to_string(min) + ", " +
                  std::to_string(max) + "]");
  }
  return v;
}

int64_t ConfigReader::GetInt(const std::string& key, int64_t fallback, int64_t min,
                             int64_t max) const {
  return Has(key) ? GetInt(key, min, max) : fallback;
}

bool ConfigReader::GetBool(const std::string& key) const {
  const YAML::Node n = Required(key);
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    Fail(key, "value '" + Show(n) + "' is not true/false");
  }
  return v;
}

bool ConfigReader::GetBool(const std::string& key, bool fallback) const {
  return Has(key) ? GetBool(key) : fallback;
}

std::string ConfigReader::GetString(const std::string& key) const {
  const YAML::Node n = Required(key);
  if (!n.IsScalar()) Fail(key, "value '" + Show(n) + "' is not a string");
  return n.Scalar();
}

std::string ConfigReader::GetString(const std::string& key, const std::string& fallback) const {
  return Has(key) ? GetString(key) : fallback;
}

std::string ConfigReader::GetEnum(const std::string& key, const std::vector<std::string>& allowed,
                                  const std::string& fallback) const {
  const std::string v = GetString(key, fallback);
  for (const auto& a : allowed) {
    if (a == v) return v;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  Fail(key, "value '" + v + "' is not one of: " + list);
}

std::vector<double> ConfigReader::GetDoubles(const std::string& key, size_t n, Range range) const {
  const YAML::Node list = Required(key);
  if (!list.IsSequence()) Fail(key, "value '" + Show(list) + "' is not a list");
  if (n != 0 && list.size() != n) {
    Fail(key, "has " + std::to_string(list.size()) + " entries, expected " + std::to_string(n));
  }
  std::vector<double> out;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    const double v = ToDouble(item, list[i]);
    CheckRange(item, v, range);
    out.push_back(v);
  }
  return out;
}

std::vector<double> ConfigReader::GetDoubles(const std::string& key, size_t n,
                                             const std::vector<double>& fallback,
                                             Range range) const {
  return Has(key) ? GetDoubles(key, n, range) : fallback;
}

bool ConfigReader::HasChild(const std::string& key) const {
  used_->insert(key);
  return node_[key].IsDefined() && node_[key].IsMap();
}

ConfigReader ConfigReader::Child(const std::string& key) const {
  const YAML::Node n = Required(key);
  if (!n.IsMap()) Fail(key, "value '" + Show(n) + "' is not a mapping");
  return ConfigReader(file_, PathOf(key) + ".", n);
}

std::vector<ConfigReader> ConfigReader::Children(const std::string& key) const {
  const YAML::Node n = Required(key);
  if (!n.IsSequence()) Fail(key, "value '" + Show(n) + "' is not a list");
  std::vector<ConfigReader> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) Fail(item, "value '" + Show(n[i]) + "' is not a mapping");
    out.push_back(ConfigReader(file_, PathOf(item) + ".", n[i]));
  }
  return out;
}

std::vector<std::string> ConfigReader::Keys() const {
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

void ConfigReader::Finish() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (used_->count(key) == 0) {
      Fail(key, "unknown key (value '" + Show(kv.second) + "')");
    }
  }
}

}  // namespace occ
