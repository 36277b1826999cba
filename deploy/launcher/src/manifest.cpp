#include "beatsync/launcher/manifest.hpp"

#include <cctype>

#include <algorithm>
#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

namespace beatsync::launch {

const std::vector<std::string>& HostRoles() {
  static const std::vector<std::string> roles = {"single-host", "imaging-cart", "robot-cart"};
  return roles;
}

namespace {
// The first of `assignments` that is not NAME=value, as the problem (empty: none).
std::string AssignmentsProblem(const std::vector<std::string>& assignments, const std::string& key) {
  for (const auto& v : assignments) {
    try {
      ParseAssignment(v, key);
    } catch (const InputError& e) {
      return e.what();
    }
  }
  return {};
}
}  // namespace

void NodeEntry::Describe(config::Schema<NodeEntry>& s) {
  s.Field("name", &NodeEntry::name, "instance name; prefixes its output", config::NotEmpty());
  s.Field("executable", &NodeEntry::executable, "program to run", config::NotEmpty());
  s.Field("args", &NodeEntry::args, "its arguments");
  s.Field("role", &NodeEntry::role, "host role", config::OneOf(HostRoles()));
  s.Field("start_delay_s", &NodeEntry::start_delay_s, "delay after the previous node, s",
          config::InRange(0.0, 60.0));
  s.Field("required", &NodeEntry::required, "its death fails the run");
  s.Field("standby", &NodeEntry::standby,
          "another node of the manifest that takes over its work (a hot standby): while that one runs, this "
          "one's death does not end the run");
  s.Field("pass_name", &NodeEntry::pass_name, "append --name <name> to its arguments");
  s.Field("rt_priority", &NodeEntry::rt_priority, "Real-time (SCHED_RR) priority passed as --rt-priority (0: none)",
          config::IntInRange(0, 99));
  s.Field("environment", &NodeEntry::environment, "environment variables for the node, NAME=value");
  s.Check("environment", [](const NodeEntry& n) { return AssignmentsProblem(n.environment, "environment"); });
}

void Manifest::Describe(config::Schema<Manifest>& s) {
  s.Field("name", &Manifest::name, "manifest name", config::NotEmpty());
  s.Field("description", &Manifest::description, "what it runs");
  s.Field("base", &Manifest::base, "a manifest (path from this file's folder) whose variables and nodes this one takes");
  s.Field("roles", &Manifest::roles, "only the nodes of these host roles (empty: all)");
  s.Check("roles", [](const Manifest& m) -> std::string {
    for (const auto& r : m.roles)
      if (std::find(HostRoles().begin(), HostRoles().end(), r) == HostRoles().end())
        return "'" + r + "' is not a host role (single-host, imaging-cart, robot-cart)";
    return {};
  });
  s.Field("environment", &Manifest::environment, "environment variables for every node, NAME=value");
  s.Check("environment", [](const Manifest& m) { return AssignmentsProblem(m.environment, "environment"); });
  s.Field("real_time", &Manifest::real_time,
          "false: every node, its base's too, at normal scheduling (rt_priority unused)");
  s.Field("stop_grace_s", &Manifest::stop_grace_s, "SIGTERM-to-SIGKILL grace, s", config::InRange(0.1, 60.0));
  s.Field("epoch_delay_s", &Manifest::epoch_delay_s, "run time origin after the launch, s",
          config::InRange(0.0, 60.0));
  s.Field("variables", &Manifest::variables, "defaults of the ${NAME} variables, NAME=value");
  s.Check("variables", [](const Manifest& m) { return AssignmentsProblem(m.variables, "variables"); });
  s.List("nodes", &Manifest::nodes, "the node processes, in start order");
  s.Check("nodes", [](const Manifest& m) -> std::string {
    std::set<std::string> names;
    for (const auto& n : m.nodes) names.insert(n.name);
    for (const auto& n : m.nodes)
      if (!n.standby.empty() && (!names.count(n.standby) || n.standby == n.name))
        return "node '" + n.name + "': standby '" + n.standby + "' is not another node of the manifest";
    return {};
  });
  s.Check("nodes", [](const Manifest& m) -> std::string {
    if (m.nodes.empty() && m.base.empty()) return "must list at least one node (or take them from a base)";
    std::set<std::string> names;
    for (const auto& n : m.nodes)
      if (!names.insert(n.name).second) return "node name '" + n.name + "' is used twice";
    return {};
  });
}

Manifest LoadManifest(const std::string& path) {
  const config::Context where{path, ""};
  const YAML::Node own = config::detail::ParseYamlFile(path);
  Manifest m;
  config::SchemaOf<Manifest>().ReadInto(own, m, where);
  if (!m.base.empty()) {
    const std::filesystem::path base = std::filesystem::path(path).parent_path() / m.base;
    if (!std::filesystem::exists(base)) where.FailAt("base", "'" + base.string() + "' does not exist");
    if (std::filesystem::weakly_canonical(base) == std::filesystem::weakly_canonical(path))
      where.FailAt("base", "a manifest cannot be its own base");
    const Manifest b = LoadManifest(base.string());
    // The base's timing, unless this file sets its own.
    if (!own["epoch_delay_s"]) m.epoch_delay_s = b.epoch_delay_s;
    if (!own["stop_grace_s"]) m.stop_grace_s = b.stop_grace_s;
    std::vector<std::string> variables = b.variables;
    variables.insert(variables.end(), m.variables.begin(), m.variables.end());
    m.variables = std::move(variables);
    // Its own nodes start first (a discovery server before its clients) and stop last.
    m.nodes.insert(m.nodes.end(), b.nodes.begin(), b.nodes.end());
    m.base.clear();
  }
  if (!m.roles.empty()) {
    for (const auto& r : m.roles)
      if (std::none_of(m.nodes.begin(), m.nodes.end(), [&](const NodeEntry& n) { return n.role == r; }))
        where.FailAt("roles", "no node has role '" + r + "'");
    std::erase_if(m.nodes, [&](const NodeEntry& n) { return std::find(m.roles.begin(), m.roles.end(), n.role) == m.roles.end(); });
    m.roles.clear();
  }
  for (auto& n : m.nodes) {
    if (!m.real_time) n.rt_priority = 0;
    std::vector<std::string> env = m.environment;
    env.insert(env.end(), n.environment.begin(), n.environment.end());
    n.environment = std::move(env);
  }
  m.environment.clear();
  // What the selection left must still hold together (a standby that is now on no node).
  config::SchemaOf<Manifest>().Validate(m, where);
  return m;
}

Manifest LoadManifests(const std::vector<std::string>& paths) {
  std::vector<Manifest> manifests;
  for (const auto& p : paths) manifests.push_back(LoadManifest(p));
  return CombineManifests(manifests);
}

Manifest CombineManifests(const std::vector<Manifest>& manifests) {
  if (manifests.empty()) throw InputError("no manifest to run");
  if (manifests.size() == 1) return manifests.front();
  Manifest all;
  all.stop_grace_s = all.epoch_delay_s = 0;
  std::set<std::string> names;
  for (const Manifest& m : manifests) {
    all.name += (all.name.empty() ? "" : "+") + m.name;
    all.description += (all.description.empty() ? "" : "; ") + m.description;
    all.stop_grace_s = std::max(all.stop_grace_s, m.stop_grace_s);
    all.epoch_delay_s = std::max(all.epoch_delay_s, m.epoch_delay_s);
    all.variables.insert(all.variables.end(), m.variables.begin(), m.variables.end());
    for (const auto& n : m.nodes) {
      if (!names.insert(n.name).second)
        throw InputError("manifests '" + all.name + "': node '" + n.name + "' is started by two of them");
      all.nodes.push_back(n);
    }
  }
  return all;
}

std::pair<std::string, std::string> ParseAssignment(const std::string& text, const std::string& where) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(where + ": '" + text + "' is not NAME=value");
  const std::string name = text.substr(0, eq);
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      throw InputError(where + ": variable name '" + name + "' may only hold letters, digits and _");
  return {name, text.substr(eq + 1)};
}

std::string ExpandVariables(const std::string& text, const std::map<std::string, std::string>& values,
                            const std::string& where) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const auto start = text.find("${", i);
    if (start == std::string::npos) {
      out += text.substr(i);
      break;
    }
    out += text.substr(i, start - i);
    const auto end = text.find('}', start);
    if (end == std::string::npos) throw InputError(where + ": unterminated '${' in '" + text + "'");
    const std::string name = text.substr(start + 2, end - start - 2);
    const auto it = values.find(name);
    if (it == values.end()) throw InputError(where + ": variable '${" + name + "}' has no value (set it with --var " + name + "=...)");
    out += it->second;
    i = end + 1;
  }
  return out;
}

}  // namespace beatsync::launch
