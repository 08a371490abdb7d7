#include "launcher/graph.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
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

// Replaces every ${NAME} of `vars` in one string value; ${RUN_DIR}, ${REPO}, ${OCC_SHARE}
// and ${BUILD} are left for Expand() at spawn time. Throws naming an undeclared variable.
std::string Substitute(const std::string& value, const Vars& vars, const std::string& origin) {
  static const std::set<std::string> kSpawnTime = {"RUN_DIR", "REPO", "OCC_SHARE", "BUILD"};
  std::string out;
  size_t i = 0;
  while (i < value.size()) {
    const size_t at = value.find("${", i);
    const size_t end = at == std::string::npos ? at : value.find('}', at);
    if (end == std::string::npos) break;
    const std::string name = value.substr(at + 2, end - at - 2);
    out += value.substr(i, at - i);
    if (kSpawnTime.count(name)) {
      out += value.substr(at, end - at + 1);
    } else if (vars.count(name)) {
      out += vars.at(name);
    } else {
      throw ConfigError(origin + ": ${" + name + "}: not a declared variable (see vars:)");
    }
    i = end + 1;
  }
  return out + value.substr(i);
}

// A command string split on spaces, then each word's variables substituted: a variable's
// value is always one argument, whatever it holds.
std::vector<std::string> ReadCommand(const ConfigReader& c, const Vars& vars) {
  std::vector<std::string> argv;
  const std::string joined = c.GetString("command");
  size_t i = 0;
  while (i < joined.size()) {
    while (i < joined.size() && joined[i] == ' ') ++i;
    size_t j = i;
    while (j < joined.size() && joined[j] != ' ') ++j;
    if (j > i) argv.push_back(Substitute(joined.substr(i, j - i), vars, c.file()));
    i = j;
  }
  if (argv.empty()) c.Fail("command", "is empty");
  return argv;
}

NodeSpec ReadNode(const ConfigReader& c, const Vars& vars) {
  NodeSpec n;
  n.name = c.GetString("name");
  if (n.name.empty() || n.name.find_first_of(" /") != std::string::npos) {
    c.Fail("name", "value '" + n.name + "' must be non-empty without spaces or '/'");
  }
  n.command = ReadCommand(c, vars);
  n.host = c.GetString("host", "local");
  n.restart = ParseRestart(c);
  n.ready_timeout_s = c.GetDouble("ready_timeout_s", 10.0, Range::Closed(0.1, 600.0));
  n.wait_ready = c.GetBool("wait_ready", true);
  n.stop_timeout_s = c.GetDouble("stop_timeout_s", 7.0, Range::Closed(0.0, 600.0));
  n.simulator = c.GetBool("simulator", false);
  n.ends_graph = c.GetBool("ends_graph", false);
  n.enabled = c.GetBool("enabled", true);
  n.check = c.GetBool("check", true);
  n.terminal = c.GetBool("terminal", false);
  n.realtime_priority = static_cast<int>(c.GetInt("realtime_priority", 0, 0, 99));
  n.restart_delay_s = c.GetDouble("restart_delay_s", n.restart_delay_s, Range::Closed(0.0, 60.0));
  n.max_restart_delay_s = c.GetDouble("max_restart_delay_s", n.max_restart_delay_s,
                                      Range::Closed(n.restart_delay_s, 600.0));
  n.max_restarts = static_cast<int>(c.GetInt("max_restarts", n.max_restarts, 0, 1000000));
  n.restart_window_s =
      c.GetDouble("restart_window_s", n.restart_window_s, Range::Closed(0.1, 86400.0));
  n.required = c.GetBool("required", false);
  n.liveness_timeout_s =
      c.GetDouble("liveness_timeout_s", n.liveness_timeout_s, Range::Closed(0.1, 3600.0));
  c.Finish();
  return n;
}

Graph ReadGraph(const ConfigReader& c, const Vars& vars) {
  Graph g;
  g.file = c.file();
  g.name = c.GetString("name");
  g.lcm_url = c.GetString("lcm_url", g.lcm_url);
  g.record = c.GetBool("record", true);
  c.Ignore("vars");  // read by DeclaredVars()
  std::set<std::string> names;
  for (const ConfigReader& node : c.Children("nodes")) {
    NodeSpec n = ReadNode(node, vars);
    if (!names.insert(n.name).second) node.Fail("name", "value '" + n.name + "' is used twice");
    const bool second_terminal =
        n.terminal && n.enabled &&
        std::any_of(g.nodes.begin(), g.nodes.end(), [](const NodeSpec& o) { return o.terminal; });
    if (second_terminal) node.Fail("terminal", "only one node can have the operator's terminal");
    if (n.enabled) g.nodes.push_back(n);
  }
  if (g.nodes.empty()) c.Fail("nodes", "must list at least one enabled node");
  c.Finish();
  return g;
}

// The graph's `vars:` with the --set overrides (which must name declared ones).
Vars DeclaredVars(const YAML::Node& root, const std::string& origin, const Vars& overrides) {
  Vars vars;
  if (root["vars"]) {
    if (!root["vars"].IsMap()) throw ConfigError(origin + ": vars: must be a mapping");
    for (const auto& kv : root["vars"]) {
      vars[kv.first.as<std::string>()] = kv.second.as<std::string>();
    }
  }
  for (const auto& [key, value] : overrides) {
    if (vars.count(key) == 0) {
      throw ConfigError(origin + ": vars." + key +
                        ": --set names a variable the graph does not declare");
    }
    vars[key] = value;
  }
  return vars;
}

// Substitutes the variables into every string value of the parsed graph except the
// nodes' commands (ReadCommand substitutes word by word) and `vars:` itself: a value is
// never spliced into the YAML text, so it cannot add keys, nodes or arguments.
void SubstituteScalars(YAML::Node node, const Vars& vars, const std::string& origin) {
  if (node.IsScalar()) {
    node = Substitute(node.Scalar(), vars, origin);
  } else if (node.IsSequence()) {
    for (YAML::Node child : node) SubstituteScalars(child, vars, origin);
  } else if (node.IsMap()) {
    for (auto kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (key != "command" && key != "vars") SubstituteScalars(kv.second, vars, origin);
    }
  }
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

Graph LoadGraph(const std::string& path, const Vars& overrides) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return ParseGraph(text.str(), path, overrides);
}

Graph ParseGraph(const std::string& yaml, const std::string& origin, const Vars& overrides) {
  YAML::Node root = ConfigReader::ParseYaml(yaml, origin);
  if (!root.IsMap()) throw ConfigError(origin + ": top level must be a mapping of keys");
  const Vars vars = DeclaredVars(root, origin, overrides);
  SubstituteScalars(root, vars, origin);
  return ReadGraph(ConfigReader::FromNode(root, origin), vars);
}

std::vector<std::string> Expand(const std::vector<std::string>& argv, const std::string& run_dir,
                                const std::string& repo, const std::string& build) {
  std::vector<std::string> out = argv;
  for (auto& a : out) {
    ReplaceAll(&a, "${RUN_DIR}", run_dir);
    ReplaceAll(&a, "${REPO}", repo);
    ReplaceAll(&a, "${OCC_SHARE}", repo);
    ReplaceAll(&a, "${BUILD}", build);
  }
  return out;
}

}  // namespace occ::launch
