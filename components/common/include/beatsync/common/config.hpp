// Typed, validated parameters loaded from YAML.
//
// Every parameter struct is a plain struct with in-class defaults and a static Describe() that
// declares each field once: its YAML key, a one-line description and the rule it must obey.
//
//   struct PingConfig {
//     double rate_hz = 100.0;
//     std::string topic = "ping";
//     static void Describe(config::Schema<PingConfig>& s) {
//       s.Field("rate_hz", &PingConfig::rate_hz, "publish rate, Hz", config::InRange(0.1, 10000.0));
//       s.Field("topic", &PingConfig::topic, "topic name", config::NotEmpty());
//     }
//   };
//   PingConfig c = config::LoadFile<PingConfig>("ping.yaml");   // throws config::ConfigError
//
// A bad file gives one ConfigError naming the file, line, key and the rule broken. Keys absent
// from the file keep their declared default (ToYaml() prints every field with it); keys the
// schema does not know are errors, so a typo is never silently ignored.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "beatsync/common/error.hpp"

namespace beatsync::config {

// The one error a bad configuration produces. what() is "<file>:<line>:<col>: <key>: <problem>".
class ConfigError : public InputError {
 public:
  ConfigError(std::string origin, int line, int column, std::string key, std::string problem);
  const std::string& origin() const { return origin_; }
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }
  int line() const { return line_; }

 private:
  std::string origin_;
  int line_;
  int column_;
  std::string key_;
  std::string problem_;
};

// Where a value came from, for error messages.
struct Context {
  std::string origin;  // file name, or "--set", or "<string>"
  std::string path;    // dotted key path of the current node, "" at the root

  Context Child(const std::string& key) const;
  Context Index(std::size_t i) const;
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& problem) const;
  [[noreturn]] void FailAt(const std::string& key, const std::string& problem) const;
};

// A rule returns an empty string when the value is acceptable, else the rule it broke.
template <typename V>
using Rule = std::function<std::string(const V&)>;

Rule<double> InRange(double lo, double hi);
Rule<double> Positive();
Rule<double> NonNegative();
Rule<std::int64_t> IntInRange(std::int64_t lo, std::int64_t hi);
Rule<std::string> NotEmpty();
Rule<std::string> OneOf(std::vector<std::string> allowed);
Rule<std::vector<double>> EachInRange(double lo, double hi);
Rule<std::vector<double>> SizeInRange(std::size_t lo, std::size_t hi);

// Shortest text that reads back to the same double ("0.1", not "0.10000000000000001").
std::string FormatDouble(double v);

namespace detail {

// Scalar conversion with errors that name the expected type.
template <typename V>
V ReadScalar(const YAML::Node& node, const Context& ctx);
template <>
double ReadScalar<double>(const YAML::Node& node, const Context& ctx);
template <>
float ReadScalar<float>(const YAML::Node& node, const Context& ctx);
template <>
bool ReadScalar<bool>(const YAML::Node& node, const Context& ctx);
template <>
std::int64_t ReadScalar<std::int64_t>(const YAML::Node& node, const Context& ctx);
template <>
int ReadScalar<int>(const YAML::Node& node, const Context& ctx);
template <>
std::uint64_t ReadScalar<std::uint64_t>(const YAML::Node& node, const Context& ctx);
template <>
std::uint32_t ReadScalar<std::uint32_t>(const YAML::Node& node, const Context& ctx);
template <>
std::string ReadScalar<std::string>(const YAML::Node& node, const Context& ctx);

template <typename V>
YAML::Node WriteScalar(const V& v) {
  if constexpr (std::is_floating_point_v<V>) {
    YAML::Node n(FormatDouble(static_cast<double>(v)));
    return n;
  } else {
    return YAML::Node(v);
  }
}

template <typename V>
struct IsVector : std::false_type {};
template <typename E>
struct IsVector<std::vector<E>> : std::true_type {};

}  // namespace detail

template <typename T>
class Schema;

// The schema of T, built once from T::Describe.
template <typename T>
const Schema<T>& SchemaOf() {
  static const Schema<T> schema = [] {
    Schema<T> s;
    T::Describe(s);
    return s;
  }();
  return schema;
}

template <typename T>
class Schema {
 public:
  struct Entry {
    std::string name;
    std::string description;
    // Reads the key's node into the object; throws ConfigError.
    std::function<void(const YAML::Node&, T&, const Context&)> read;
    // The field's value as a YAML node.
    std::function<YAML::Node(const T&)> write;
    // Emits "key: value  # description" (recursing into groups).
    std::function<void(YAML::Emitter&, const T&, bool comments)> emit;
    // Checks a value that was not read from the file (a default, or set in code).
    std::function<void(const T&, const Context&)> validate;
  };

  // A scalar, enum-free field: bool, integers, floating point, string, or a vector of numbers.
  template <typename V>
  Schema& Field(std::string name, V T::*member, std::string description,
               std::type_identity_t<Rule<V>> rule = {}) {
    Entry e;
    e.name = name;
    e.description = std::move(description);
    e.read = [member, rule](const YAML::Node& node, T& obj, const Context& ctx) {
      V value = ReadValue<V>(node, ctx);
      if (rule) {
        std::string broken = rule(value);
        if (!broken.empty()) ctx.Fail(node, broken + ", got " + Describe(value));
      }
      obj.*member = std::move(value);
    };
    e.write = [member](const T& obj) { return WriteValue<V>(obj.*member); };
    e.emit = [member, desc = e.description, name](YAML::Emitter& out, const T& obj, bool comments) {
      out << YAML::Key << name << YAML::Value << WriteValue<V>(obj.*member);
      if (comments && !desc.empty()) out << YAML::Comment(desc);
    };
    e.validate = [member, rule, name](const T& obj, const Context& ctx) {
      if (!rule) return;
      std::string broken = rule(obj.*member);
      if (!broken.empty()) ctx.FailAt(name, broken + ", got " + Describe(obj.*member));
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // An enumeration stored by name, e.g. {{"tustin", Method::kTustin}, {"zoh", Method::kZoh}}.
  template <typename E>
  Schema& Enum(std::string name, E T::*member, std::string description,
               std::vector<std::pair<std::string, E>> names) {
    Entry e;
    e.name = name;
    e.description = std::move(description);
    auto table = std::make_shared<std::vector<std::pair<std::string, E>>>(std::move(names));
    e.read = [member, table](const YAML::Node& node, T& obj, const Context& ctx) {
      std::string text = detail::ReadScalar<std::string>(node, ctx);
      for (const auto& [n, v] : *table) {
        if (n == text) {
          obj.*member = v;
          return;
        }
      }
      ctx.Fail(node, "must be one of " + JoinNames(*table) + ", got '" + text + "'");
    };
    e.write = [member, table](const T& obj) { return YAML::Node(NameOf(*table, obj.*member)); };
    e.emit = [member, table, desc = e.description, name](YAML::Emitter& out, const T& obj,
                                                         bool comments) {
      out << YAML::Key << name << YAML::Value << NameOf(*table, obj.*member);
      if (comments) out << YAML::Comment(desc + " (" + JoinNames(*table) + ")");
    };
    e.validate = [](const T&, const Context&) {};
    entries_.push_back(std::move(e));
    return *this;
  }

  // A nested struct with its own Describe().
  template <typename S>
  Schema& Group(std::string name, S T::*member, std::string description) {
    Entry e;
    e.name = name;
    e.description = std::move(description);
    e.read = [member](const YAML::Node& node, T& obj, const Context& ctx) {
      SchemaOf<S>().ReadInto(node, obj.*member, ctx);
    };
    e.write = [member](const T& obj) { return SchemaOf<S>().ToNode(obj.*member); };
    e.emit = [member, desc = e.description, name](YAML::Emitter& out, const T& obj, bool comments) {
      out << YAML::Key << name;
      if (comments && !desc.empty()) out << YAML::Comment(desc);
      out << YAML::Value;
      SchemaOf<S>().Emit(out, obj.*member, comments);
    };
    e.validate = [member, name](const T& obj, const Context& ctx) {
      SchemaOf<S>().Validate(obj.*member, ctx.Child(name));
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // A list of structs, each with its own Describe().
  template <typename S>
  Schema& List(std::string name, std::vector<S> T::*member, std::string description) {
    Entry e;
    e.name = name;
    e.description = std::move(description);
    e.read = [member](const YAML::Node& node, T& obj, const Context& ctx) {
      if (!node.IsSequence() && !node.IsNull()) ctx.Fail(node, "expected a list");
      std::vector<S> items;
      if (node.IsSequence()) {
        for (std::size_t i = 0; i < node.size(); ++i) {
          S item{};
          SchemaOf<S>().ReadInto(node[i], item, ctx.Index(i));
          items.push_back(std::move(item));
        }
      }
      obj.*member = std::move(items);
    };
    e.write = [member](const T& obj) {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (const S& item : obj.*member) seq.push_back(SchemaOf<S>().ToNode(item));
      return seq;
    };
    e.emit = [member, desc = e.description, name](YAML::Emitter& out, const T& obj, bool comments) {
      out << YAML::Key << name;
      if (comments && !desc.empty()) out << YAML::Comment(desc);
      out << YAML::Value << YAML::BeginSeq;
      for (const S& item : obj.*member) SchemaOf<S>().Emit(out, item, comments);
      out << YAML::EndSeq;
    };
    e.validate = [member, name](const T& obj, const Context& ctx) {
      const auto& items = obj.*member;
      for (std::size_t i = 0; i < items.size(); ++i)
        SchemaOf<S>().Validate(items[i], ctx.Child(name).Index(i));
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // A rule across fields, checked after the struct is read; `key` names the field blamed.
  Schema& Check(std::string key, std::function<std::string(const T&)> rule) {
    checks_.push_back({std::move(key), std::move(rule)});
    return *this;
  }

  // Reads a mapping into obj (fields absent from the node keep obj's values).
  void ReadInto(const YAML::Node& node, T& obj, const Context& ctx) const {
    if (node.IsNull()) {
      Validate(obj, ctx);
      return;
    }
    if (!node.IsMap()) ctx.Fail(node, "expected a mapping of keys to values");
    std::vector<bool> seen(entries_.size(), false);
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      std::size_t idx = Find(key);
      if (idx == entries_.size())
        ctx.Child(key).Fail(it->first, "unknown key (known keys: " + KnownKeys() + ")");
      if (seen[idx]) ctx.Child(key).Fail(it->first, "key given twice");
      seen[idx] = true;
      entries_[idx].read(it->second, obj, ctx.Child(key));
    }
    for (std::size_t i = 0; i < entries_.size(); ++i)
      if (!seen[i]) entries_[i].validate(obj, ctx);
    RunChecks(obj, ctx, &node);
  }

  // Checks every rule of an object built in code.
  void Validate(const T& obj, const Context& ctx) const {
    for (const Entry& e : entries_) e.validate(obj, ctx);
    RunChecks(obj, ctx, nullptr);
  }

  YAML::Node ToNode(const T& obj) const {
    YAML::Node map(YAML::NodeType::Map);
    for (const Entry& e : entries_) map[e.name] = e.write(obj);
    return map;
  }

  void Emit(YAML::Emitter& out, const T& obj, bool comments) const {
    out << YAML::BeginMap;
    for (const Entry& e : entries_) e.emit(out, obj, comments);
    out << YAML::EndMap;
  }

  const std::vector<Entry>& entries() const { return entries_; }

 private:
  struct CrossCheck {
    std::string key;
    std::function<std::string(const T&)> rule;
  };

  template <typename V>
  static V ReadValue(const YAML::Node& node, const Context& ctx) {
    if constexpr (detail::IsVector<V>::value) {
      using E = typename V::value_type;
      if (!node.IsSequence()) ctx.Fail(node, "expected a list");
      V out;
      for (std::size_t i = 0; i < node.size(); ++i)
        out.push_back(detail::ReadScalar<E>(node[i], ctx.Index(i)));
      return out;
    } else {
      return detail::ReadScalar<V>(node, ctx);
    }
  }

  template <typename V>
  static YAML::Node WriteValue(const V& v) {
    if constexpr (detail::IsVector<V>::value) {
      YAML::Node seq(YAML::NodeType::Sequence);
      seq.SetStyle(YAML::EmitterStyle::Flow);
      for (const auto& x : v) seq.push_back(detail::WriteScalar(x));
      return seq;
    } else {
      return detail::WriteScalar(v);
    }
  }

  template <typename V>
  static std::string Describe(const V& v) {
    if constexpr (std::is_same_v<V, std::string>) {
      return "'" + v + "'";
    } else if constexpr (std::is_same_v<V, bool>) {
      return v ? "true" : "false";
    } else if constexpr (std::is_floating_point_v<V>) {
      return FormatDouble(static_cast<double>(v));
    } else if constexpr (detail::IsVector<V>::value) {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Describe(v[i]);
      return s + "]";
    } else {
      return std::to_string(v);
    }
  }

  template <typename E>
  static std::string JoinNames(const std::vector<std::pair<std::string, E>>& table) {
    std::string s;
    for (std::size_t i = 0; i < table.size(); ++i) s += (i ? ", " : "") + table[i].first;
    return s;
  }

  template <typename E>
  static std::string NameOf(const std::vector<std::pair<std::string, E>>& table, E v) {
    for (const auto& [n, x] : table)
      if (x == v) return n;
    return "<invalid>";
  }

  std::size_t Find(const std::string& key) const {
    for (std::size_t i = 0; i < entries_.size(); ++i)
      if (entries_[i].name == key) return i;
    return entries_.size();
  }

  std::string KnownKeys() const {
    std::string s;
    for (std::size_t i = 0; i < entries_.size(); ++i) s += (i ? ", " : "") + entries_[i].name;
    return s;
  }

  void RunChecks(const T& obj, const Context& ctx, const YAML::Node* node) const {
    for (const CrossCheck& c : checks_) {
      std::string broken = c.rule(obj);
      if (broken.empty()) continue;
      if (node != nullptr && node->IsMap() && (*node)[c.key]) ctx.Child(c.key).Fail((*node)[c.key], broken);
      if (node != nullptr) ctx.Child(c.key).Fail(*node, broken);
      ctx.FailAt(c.key, broken);
    }
  }

  std::vector<Entry> entries_;
  std::vector<CrossCheck> checks_;
};

// Parses YAML text (origin names it in errors) into a T starting from its defaults.
template <typename T>
T LoadString(const std::string& text, const std::string& origin);

// Parses a YAML file into a T starting from its defaults.
template <typename T>
T LoadFile(const std::string& path);

// The fully resolved value as YAML (every field), with descriptions as comments if asked.
template <typename T>
std::string ToYaml(const T& value, bool comments = true);

// Applies "path.to.key=value" (value parsed as YAML) to obj; the result is validated. Errors
// name the option the assignment came from (`option`, "--set" by default).
template <typename T>
void ApplyOverride(T& obj, const std::string& assignment, const std::string& option = "--set");

// The file a configuration name stands for: a path (it has a '/' or ends in .yaml) as given,
// else <config_dir>/<folder>/<name>.yaml. A name with no such file throws ConfigError naming
// `what` and listing the names there are.
std::string ResolveNamedFile(const std::string& name_or_file, const std::string& config_dir, const std::string& folder,
                             const std::string& what);

// Checks every rule of an object built in code; throws ConfigError.
template <typename T>
void Validate(const T& value, const std::string& origin = "<code>") {
  SchemaOf<T>().Validate(value, Context{origin, ""});
}

namespace detail {
YAML::Node ParseYaml(const std::string& text, const std::string& origin);
YAML::Node ParseYamlFile(const std::string& path);
// Replaces the node at a dotted path in a tree; throws ConfigError if the path does not exist.
void SetAtPath(YAML::Node root, const std::string& path, const YAML::Node& value,
               const std::string& assignment, const std::string& option = "--set");
}  // namespace detail

template <typename T>
T LoadString(const std::string& text, const std::string& origin) {
  YAML::Node root = detail::ParseYaml(text, origin);
  T value;
  SchemaOf<T>().ReadInto(root, value, Context{origin, ""});
  return value;
}

template <typename T>
T LoadFile(const std::string& path) {
  YAML::Node root = detail::ParseYamlFile(path);
  T value;
  SchemaOf<T>().ReadInto(root, value, Context{path, ""});
  return value;
}

template <typename T>
std::string ToYaml(const T& value, bool comments) {
  YAML::Emitter out;
  out.SetIndent(2);
  SchemaOf<T>().Emit(out, value, comments);
  return std::string(out.c_str()) + "\n";
}

template <typename T>
void ApplyOverride(T& obj, const std::string& assignment, const std::string& option) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(option, 0, 0, assignment, "expected path.to.key=value");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node tree = SchemaOf<T>().ToNode(obj);
  YAML::Node value = detail::ParseYaml(text.empty() ? "''" : text, option + " " + path);
  detail::SetAtPath(tree, path, value, assignment, option);
  T updated = obj;
  SchemaOf<T>().ReadInto(tree, updated, Context{option + " " + assignment, ""});
  obj = std::move(updated);
}

}  // namespace beatsync::config
