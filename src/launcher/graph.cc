#include "launcher/graph.h"

#include <fstream>
#include <set>
#include <sstream>

#include "common/config.h"

namespace occ::launch {
namespace {

Restart ParseRestart(const ConfigReader& c) {
  const std::string r = c.GetEnum("restart", {"never", "always", "on-failure"}, "never");
  if (r == "always") return Restart::kAlways;
  if (r == "on-failure") return Restart::kOnFailure;
  return Restart::kNever;
}

std::vector<std::string> ReadCommand(const ConfigReader& c) {
  // A command is a YAML list of strings; a plain string is split on spaces.
  std::vector<std::string> argv;
  const std::string joined = c.GetString("command");
  size_t i = 0;
  while (i < joined.size()) {
    while (i < joined.size() && joined[i] == ' ') ++i;
    size_t j = i;
    while (j < joined.size() && joined[j] != ' ') ++j;
    if (j > i) argv.push_back(joined.substr(i, j - i));
    i = j;
  }
  if (argv.empty()) c.Fail("command", "is empty");
  return argv;
}

NodeSpec ReadNode(const ConfigReader& c) {
  NodeSpec n;
  n.name = c.GetString("name");
  if (n.name.empty() || n.name.find_first_of(" /") != std::string::npos) {
    c.Fail("name", "value '" + n.name + "' must be non-empty without spaces or '/'");
  }
  n.command = ReadCommand(c);
  n.host = c.GetString("host", "local");
  n.restart = ParseRestart(c);
  n.ready_timeout_s = c.GetDouble("ready_timeout_s", 10.0, Range::Closed(0.1, 600.0));
  n.wait_ready = c.GetBool("wait_ready", true);
  n.stop_timeout_s = c.GetDouble("stop_timeout_s", 7.0, Range::Closed(0.0, 600.0));
  n.simulator = c.GetBool("simulator", false);
  n.ends_graph = c.GetBool("ends_graph", false);
  n.enabled = c.GetBool("enabled", true);
  n.check = c.GetBool("check", true);
  c.Finish();
  return n;
}

Graph ReadGraph(const ConfigReader& c) {
  Graph g;
  g.file = c.file();
  g.name = c.GetString("name");
  g.lcm_url = c.GetString("lcm_url", g.lcm_url);
  g.record = c.GetBool("record", true);
  c.Ignore("vars");  // substituted before parsing
  std::set<std::string> names;
  for (const ConfigReader& node : c.Children("nodes")) {
    NodeSpec n = ReadNode(node);
    if (!names.insert(n.name).second) node.Fail("name", "value '" + n.name + "' is used twice");
    if (n.enabled) g.nodes.push_back(n);
  }
  if (g.nodes.empty()) c.Fail("nodes", "must list at least one enabled node");
  c.Finish();
  return g;
}

void ReplaceAll(std::string* s, const std::string& from, const std::string& to) {
  for (size_t at = s->find(from); at != std::string::npos; at = s->find(from, at + to.size())) {
    s->replace(at, from.size(), to);
  }
}

}  // namespace

bool Graph::HasSimulator() const {
  for (const auto& n : nodes) {
    if (n.simulator) return true;
  }
  return false;
}

// Substitutes ${NAME} for the graph's variables; ${RUN_DIR}, ${REPO} and ${BUILD} are
// left for Expand() at spawn time.
std::string SubstituteVars(const std::string& yaml, const std::string& origin,
                           const Vars& overrides) {
  Vars vars;
  const ConfigReader raw = ConfigReader::FromString(yaml, origin);
  if (raw.HasChild("vars")) {
    const ConfigReader v = raw.Child("vars");
    for (const std::string& key : v.Keys()) vars[key] = v.GetString(key);
  }
  for (const auto& [key, value] : overrides) {
    if (vars.count(key) == 0) {
      throw ConfigError(origin + ": vars." + key +
                        ": --set names a variable the graph does not declare");
    }
    vars[key] = value;
  }
  static const std::set<std::string> kSpawnTime = {"RUN_DIR", "REPO", "BUILD"};
  std::string out;
  size_t i = 0;
  while (i < yaml.size()) {
    const size_t at = yaml.find("${", i);
    if (at == std::string::npos) break;
    const size_t end = yaml.find('}', at);
    if (end == std::string::npos) break;
    const std::string name = yaml.substr(at + 2, end - at - 2);
    out += yaml.substr(i, at - i);
    if (kSpawnTime.count(name)) {
      out += yaml.substr(at, end - at + 1);
    } else if (vars.count(name)) {
      out += vars[name];
    } else {
      throw ConfigError(origin + ": ${" + name + "}: not a declared variable (see vars:)");
    }
    i = end + 1;
  }
  return out + yaml.substr(i);
}

Graph LoadGraph(const std::string& path, const Vars& overrides) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return ParseGraph(text.str(), path, overrides);
}

Graph ParseGraph(const std::string& yaml, const std::string& origin, const Vars& overrides) {
  return ReadGraph(ConfigReader::FromString(SubstituteVars(yaml, origin, overrides), origin));
}

std::vector<std::string> Expand(const std::vector<std::string>& argv, const std::string& run_dir,
                                const std::string& repo, const std::string& build) {
  std::vector<std::string> out = argv;
  for (auto& a : out) {
    ReplaceAll(&a, "${RUN_DIR}", run_dir);
    ReplaceAll(&a, "${REPO}", repo);
    ReplaceAll(&a, "${BUILD}", build);
  }
  return out;
}

}  // namespace occ::launch
