// The topic registry (beatsync/idl/topics.hpp) against what depends on it: docs/topics.md's
// table, the recorder's tables, and the QoS profiles in config/dds/.
#include "beatsync/idl/topics.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "beatsync/recorder/topics.hpp"
#include "test_support.hpp"

namespace beatsync {
namespace {

struct Entry {
  std::string type, publishers, subscribers;
};

std::map<std::string, Entry> Registry() {
  std::map<std::string, Entry> out;
  topics::ForEachTopic([&](const auto& t) { out[t.name] = {t.type, t.publishers, t.subscribers}; });
  return out;
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(TopicRegistry, NamesAreUniqueAndEachIsOnce) {
  int n = 0;
  topics::ForEachTopic([&](const auto&) { ++n; });
  EXPECT_EQ(static_cast<int>(Registry().size()), n);
  EXPECT_GE(n, 15);
}

TEST(TopicRegistry, DocsTopicsTableIsTheRegistry) {
  const std::string doc = Read(testing::SourceDir() + "/docs/topics.md");
  ASSERT_FALSE(doc.empty());
  // | `name` | `Type` ... | publishers | subscribers | ...
  const std::regex row(R"(^\| `([a-z/_]+)` \| `([A-Za-z]+)`[^|]*\| ([^|]+) \| ([^|]+) \|)");
  std::map<std::string, Entry> documented;
  std::istringstream lines(doc);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) documented[m[1]] = {m[2], m[3], m[4]};
  }
  const auto registry = Registry();
  for (const auto& [name, e] : registry) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(documented.count(name)) << "docs/topics.md has no row for it";
    EXPECT_EQ(documented[name].type, e.type);
    EXPECT_EQ(documented[name].publishers, e.publishers);
    EXPECT_EQ(documented[name].subscribers, e.subscribers);
  }
  for (const auto& [name, e] : documented) EXPECT_TRUE(registry.count(name)) << name << ": documented, not in the registry";
}

TEST(TopicRegistry, TheRecorderHasATableForEveryTopicButThePingReply) {
  std::set<std::string> recorded;
  for (const auto& t : recorder::AllTopics()) recorded.insert(t);
  for (const auto& [name, e] : Registry()) {
    if (name == topics::kPingEcho.name) continue;
    EXPECT_TRUE(recorded.count(name)) << name;
  }
  for (const auto& t : recorded) EXPECT_TRUE(Registry().count(t)) << t << ": recorded, not in the registry";
}

TEST(TopicRegistry, EveryTopicHasItsQosProfilesInConfigDds) {
  std::string xml;
  for (const char* f : {"streams.xml", "events.xml", "control.xml", "safety.xml"}) xml += Read(testing::ConfigDir() + "/dds/" + f);
  for (const auto& [name, e] : Registry()) {
    if (name == topics::kRobotCommand.name) {
      for (const char* p : {topics::kRobotCommandPrimaryProfile, topics::kRobotCommandBackupProfile})
        EXPECT_NE(xml.find("profile_name=\"" + std::string(p) + "\""), std::string::npos) << p;
    }
    EXPECT_NE(xml.find("profile_name=\"" + name + "\""), std::string::npos) << name;
  }
}

}  // namespace
}  // namespace beatsync
