#include "beatsync/launcher/manifest.hpp"

#include <cctype>

#include <set>

namespace beatsync::launch {

void NodeEntry::Describe(config::Schema<NodeEntry>& s) {
  s.Field("name", &NodeEntry::name, "instance name; prefixes its output", config::NotEmpty());
  s.Field("executable", &NodeEntry::executable, "program to run", config::NotEmpty());
  s.Field("args", &NodeEntry::args, "its arguments");
  s.Field("role", &NodeEntry::role, "host role",
          config::OneOf({"single-host", "imaging-cart", "robot-cart"}));
  s.Field("start_delay_s", &NodeEntry::start_delay_s, "delay after the previous node, s",
          config::InRange(0.0, 60.0));
  s.Field("required", &NodeEntry::required, "its death fails the run");
  s.Field("standby", &NodeEntry::standby,
          "another node of the manifest that takes over its work (a hot standby): while that one runs, this "
          "one's death does not end the run");
  s.Field("pass_name", &NodeEntry::pass_name, "append --name <name> to its arguments");
  s.Field("rt_priority", &NodeEntry::rt_priority, "SCHED_FIFO priority passed as --rt-priority (0: none)",
          config::IntInRange(0, 99));
}

void Manifest::Describe(config::Schema<Manifest>& s) {
  s.Field("name", &Manifest::name, "manifest name", config::NotEmpty());
  s.Field("description", &Manifest::description, "what it runs");
  s.Field("stop_grace_s", &Manifest::stop_grace_s, "SIGTERM-to-SIGKILL grace, s", config::InRange(0.1, 60.0));
  s.Field("epoch_delay_s", &Manifest::epoch_delay_s, "run time origin after the launch, s",
          config::InRange(0.0, 60.0));
  s.Field("variables", &Manifest::variables, "defaults of the ${NAME} variables, NAME=value");
  s.Check("variables", [](const Manifest& m) -> std::string {
    for (const auto& v : m.variables) {
      try {
        ParseAssignment(v, "variables");
      } catch (const InputError& e) {
        return e.what();
      }
    }
    return {};
  });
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
    if (m.nodes.empty()) return "must list at least one node";
    std::set<std::string> names;
    for (const auto& n : m.nodes)
      if (!names.insert(n.name).second) return "node name '" + n.name + "' is used twice";
    return {};
  });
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
