#include "beatsync/common/config.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace beatsync::config {

namespace {
// "<origin>[:<line>:<col>]: [<key>: ]<problem>" (built with a stream: GCC 12's -Wrestrict
// misfires on chains of std::string operator+).
std::string Message(const std::string& origin, int line, int column, const std::string& key,
                    const std::string& problem) {
  std::ostringstream s;
  s << origin;
  if (line > 0) s << ':' << line << ':' << column;
  s << ": ";
  if (!key.empty()) s << key << ": ";
  s << problem;
  return s.str();
}
}  // namespace

ConfigError::ConfigError(std::string origin, int line, int column, std::string key,
                         std::string problem)
    : InputError(Message(origin, line, column, key, problem)),
      origin_(std::move(origin)),
      line_(line),
      column_(column),
      key_(std::move(key)),
      problem_(std::move(problem)) {}

Context Context::Child(const std::string& key) const {
  return Context{origin, path.empty() ? key : path + "." + key};
}

Context Context::Index(std::size_t i) const {
  return Context{origin, path + "[" + std::to_string(i) + "]"};
}

void Context::Fail(const YAML::Node& node, const std::string& problem) const {
  const YAML::Mark m = node.Mark();
  const bool known = !m.is_null() && m.line >= 0;
  throw ConfigError(origin, known ? m.line + 1 : 0, known ? m.column + 1 : 0, path, problem);
}

void Context::FailAt(const std::string& key, const std::string& problem) const {
  throw ConfigError(origin, 0, 0, Child(key).path, problem);
}

std::string FormatDouble(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, res.ptr);
  // Keep a decimal point or exponent so that YAML readers see a float, not an int.
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

Rule<double> InRange(double lo, double hi) {
  return [lo, hi](const double& v) -> std::string {
    if (std::isfinite(v) && v >= lo && v <= hi) return {};
    return "must be in [" + FormatDouble(lo) + ", " + FormatDouble(hi) + "]";
  };
}

Rule<double> Positive() {
  return [](const double& v) -> std::string {
    return (std::isfinite(v) && v > 0) ? std::string() : "must be a finite number > 0";
  };
}

Rule<double> NonNegative() {
  return [](const double& v) -> std::string {
    return (std::isfinite(v) && v >= 0) ? std::string() : "must be a finite number >= 0";
  };
}

Rule<std::int64_t> IntInRange(std::int64_t lo, std::int64_t hi) {
  return [lo, hi](const std::int64_t& v) -> std::string {
    if (v >= lo && v <= hi) return {};
    return "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  };
}

Rule<std::string> NotEmpty() {
  return [](const std::string& v) -> std::string {
    return v.empty() ? "must not be empty" : std::string();
  };
}

Rule<std::string> OneOf(std::vector<std::string> allowed) {
  return [allowed](const std::string& v) -> std::string {
    for (const auto& a : allowed)
      if (a == v) return {};
    std::string s = "must be one of ";
    for (std::size_t i = 0; i < allowed.size(); ++i) s += (i ? ", " : "") + allowed[i];
    return s;
  };
}

Rule<std::vector<double>> EachInRange(double lo, double hi) {
  auto one = InRange(lo, hi);
  return [one](const std::vector<double>& v) -> std::string {
    for (std::size_t i = 0; i < v.size(); ++i) {
      std::string broken = one(v[i]);
      if (!broken.empty()) return "element " + std::to_string(i) + " " + broken;
    }
    return {};
  };
}

Rule<std::vector<double>> SizeInRange(std::size_t lo, std::size_t hi) {
  return [lo, hi](const std::vector<double>& v) -> std::string {
    if (v.size() >= lo && v.size() <= hi) return {};
    return "must have between " + std::to_string(lo) + " and " + std::to_string(hi) + " elements";
  };
}

namespace detail {

namespace {
const std::string& ScalarOrFail(const YAML::Node& node, const Context& ctx, const char* what) {
  if (!node.IsScalar()) ctx.Fail(node, std::string("expected ") + what);
  return node.Scalar();
}

template <typename I>
I ReadInteger(const YAML::Node& node, const Context& ctx, const char* what) {
  const std::string& s = ScalarOrFail(node, ctx, what);
  I value{};
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (begin != end && *begin == '+') ++begin;
  auto res = std::from_chars(begin, end, value);
  if (res.ec == std::errc::result_out_of_range) ctx.Fail(node, std::string("out of range for ") + what);
  if (res.ec != std::errc() || res.ptr != end)
    ctx.Fail(node, std::string("expected ") + what + ", got '" + s + "'");
  return value;
}
}  // namespace

template <>
double ReadScalar<double>(const YAML::Node& node, const Context& ctx) {
  const std::string& s = ScalarOrFail(node, ctx, "a number");
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::numeric_limits<double>::quiet_NaN();
  if (s == ".inf" || s == "+.inf" || s == ".Inf") return std::numeric_limits<double>::infinity();
  if (s == "-.inf" || s == "-.Inf") return -std::numeric_limits<double>::infinity();
  double value = 0;
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (begin != end && *begin == '+') ++begin;
  auto res = std::from_chars(begin, end, value);
  if (res.ec != std::errc() || res.ptr != end || begin == end)
    ctx.Fail(node, "expected a number, got '" + s + "'");
  return value;
}

template <>
float ReadScalar<float>(const YAML::Node& node, const Context& ctx) {
  return static_cast<float>(ReadScalar<double>(node, ctx));
}

template <>
bool ReadScalar<bool>(const YAML::Node& node, const Context& ctx) {
  const std::string& s = ScalarOrFail(node, ctx, "true or false");
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  ctx.Fail(node, "expected true or false, got '" + s + "'");
}

template <>
std::int64_t ReadScalar<std::int64_t>(const YAML::Node& node, const Context& ctx) {
  return ReadInteger<std::int64_t>(node, ctx, "an integer");
}

template <>
int ReadScalar<int>(const YAML::Node& node, const Context& ctx) {
  return ReadInteger<int>(node, ctx, "an integer");
}

template <>
std::uint64_t ReadScalar<std::uint64_t>(const YAML::Node& node, const Context& ctx) {
  return ReadInteger<std::uint64_t>(node, ctx, "a non-negative integer");
}

template <>
std::uint32_t ReadScalar<std::uint32_t>(const YAML::Node& node, const Context& ctx) {
  return ReadInteger<std::uint32_t>(node, ctx, "a non-negative integer");
}

template <>
std::string ReadScalar<std::string>(const YAML::Node& node, const Context& ctx) {
  if (node.IsNull()) return {};
  return ScalarOrFail(node, ctx, "a string");
}

YAML::Node ParseYaml(const std::string& text, const std::string& origin) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(origin, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg);
  }
}

YAML::Node ParseYamlFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, 0, "", std::string("cannot open: ") + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseYaml(ss.str(), path);
}

void SetAtPath(YAML::Node root, const std::string& path, const YAML::Node& value,
               const std::string& assignment, const std::string& option) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YAML::Node node = root;
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    walked += (walked.empty() ? "" : ".") + part;
    const bool last = i + 1 == parts.size();
    if (node.IsMap()) {
      if (!node[part]) throw ConfigError(option, 0, 0, walked, "unknown key in '" + assignment + "'");
      if (last) {
        node[part] = value;
        return;
      }
      node.reset(node[part]);
    } else if (node.IsSequence()) {
      std::size_t idx = 0;
      auto res = std::from_chars(part.data(), part.data() + part.size(), idx);
      if (res.ec != std::errc() || res.ptr != part.data() + part.size() || idx >= node.size())
        throw ConfigError(option, 0, 0, walked,
                          "not an index of a list of " + std::to_string(node.size()));
      if (last) {
        node[idx] = value;
        return;
      }
      node.reset(node[idx]);
    } else {
      throw ConfigError(option, 0, 0, walked, "is a value, not a group");
    }
  }
}

}  // namespace detail
std::string ResolveNamedFile(const std::string& name_or_file, const std::string& config_dir, const std::string& folder,
                             const std::string& what) {
  namespace fs = std::filesystem;
  const bool looks_like_path = name_or_file.find('/') != std::string::npos ||
                               (name_or_file.size() > 5 && name_or_file.substr(name_or_file.size() - 5) == ".yaml");
  if (looks_like_path) return name_or_file;
  const std::string dir = config_dir + "/" + folder;
  const std::string path = dir + "/" + name_or_file + ".yaml";
  if (fs::exists(path)) return path;
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError(name_or_file, 0, 0, "", "no such " + what + " in " + dir + " (known: " + known + ")");
}

}  // namespace beatsync::config
