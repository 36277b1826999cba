// beatsync-console: a live web view of the running system, and a Foxglove WebSocket server.
// It reads the topics of the registry (the recording's field lists decode them), and serves on
// one address (127.0.0.1 by default) both its own page (HTTP GET /) and the Foxglove protocol
// (WebSocket, subprotocol foxglove.websocket.v1): one channel per topic, JSON-encoded, us/frame
// as JPEG foxglove.CompressedImage, and console/nodes, each node's health as the console sees
// it. With --recording FILE it plays a recording instead, with a time slider on the page.
//
// It never touches the control path: its readers are best effort (the three state topics
// aside, read as their own readers do), frames arrive on a participant of their own, each
// channel is rate-limited, and each client has a bounded send queue (data is dropped for a
// client that reads slowly, and a client that stops reading is dropped).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/health.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/console/frame_image.hpp"
#include "beatsync/console/hub.hpp"
#include "beatsync/console/node_health.hpp"
#include "beatsync/console/sample_json.hpp"
#include "beatsync/console/web_server.hpp"
#include "beatsync/idl/topics.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "beatsync/recorder/topics.hpp"

namespace beatsync::console {
const std::map<std::string, std::string>& WebFiles();  // the page (console_web_files.cpp, generated)
}

namespace beatsync {
namespace {

using console::Hub;
using nlohmann::json;

constexpr const char* kNodesChannel = "console/nodes";

struct ConsoleConfig {
  std::string address = "127.0.0.1";  // the one address it serves on
  int port = 8765;                     // HTTP and WebSocket port (0: any free one, logged)
  std::vector<std::string> topics;     // topics to serve (empty: all but ping and clock/*)
  std::vector<std::string> exclude;    // topics not to serve
  std::vector<std::string> bulk_topics = {topics::kUsFrame.name};  // read on a participant of their own
  int bulk_priority = 20;              // real-time (SCHED_RR) priority of that participant's threads (when real-time)
  double max_rate_hz = 100.0;          // each channel at most this many messages a second
  double frame_rate_hz = 30.0;         // us/frame at most this many a second
  int frame_max_width = 320;           // frames downscaled to this width, px
  int jpeg_quality = 75;               // frames' JPEG quality
  double nodes_rate_hz = 5.0;          // console/nodes this many times a second
  int client_queue_kib = 2048;         // a client's data is dropped while its queue holds this much
  int client_drop_kib = 8192;          // a client whose queue passes this is dropped

  static void Describe(config::Schema<ConsoleConfig>& s) {
    auto known = [](const std::vector<std::string>& list) -> std::string {
      const auto all = recorder::AllTopics();
      for (const auto& t : list)
        if (std::find(all.begin(), all.end(), t) == all.end()) return "'" + t + "' is not a topic of the system";
      return {};
    };
    s.Field("address", &ConsoleConfig::address,
            "the one IP address it serves on (127.0.0.1: this machine only; a site that wants the view on its "
            "network names the cart's address, never 0.0.0.0 by default)",
            config::NotEmpty());
    s.Field("port", &ConsoleConfig::port, "HTTP and WebSocket port (0: any free one, logged)",
            config::IntInRange(0, 65535));
    s.Field("topics", &ConsoleConfig::topics, "topics to serve (empty: all but ping and clock/*)");
    s.Check("topics", [known](const ConsoleConfig& c) { return known(c.topics); });
    s.Field("exclude", &ConsoleConfig::exclude, "topics not to serve");
    s.Check("exclude", [known](const ConsoleConfig& c) { return known(c.exclude); });
    s.Field("bulk_topics", &ConsoleConfig::bulk_topics,
            "topics read on a second participant, so that encoding a frame never holds up the 100 Hz streams");
    s.Check("bulk_topics", [known](const ConsoleConfig& c) { return known(c.bulk_topics); });
    s.Field("bulk_priority", &ConsoleConfig::bulk_priority,
            "Real-time (SCHED_RR) priority of the bulk participant's threads when the console runs real-time (below its "
            "other threads: a frame's JPEG must not delay the small streams)",
            config::IntInRange(1, 99));
    s.Field("max_rate_hz", &ConsoleConfig::max_rate_hz, "each channel at most this many messages a second",
            config::InRange(1.0, 10000.0));
    s.Field("frame_rate_hz", &ConsoleConfig::frame_rate_hz, "us/frame at most this many a second",
            config::InRange(1.0, 1000.0));
    s.Field("frame_max_width", &ConsoleConfig::frame_max_width, "frames are downscaled to this width, px",
            config::IntInRange(16, 4096));
    s.Field("jpeg_quality", &ConsoleConfig::jpeg_quality, "frames' JPEG quality", config::IntInRange(1, 100));
    s.Field("nodes_rate_hz", &ConsoleConfig::nodes_rate_hz, "console/nodes (per-node health) this many times a second",
            config::InRange(0.5, 50.0));
    s.Field("client_queue_kib", &ConsoleConfig::client_queue_kib,
            "a client's data messages are dropped while its send queue holds this much, KiB", config::IntInRange(16, 1 << 20));
    s.Field("client_drop_kib", &ConsoleConfig::client_drop_kib,
            "a client whose send queue passes this anyway is disconnected, KiB", config::IntInRange(16, 1 << 20));
    s.Check("client_drop_kib", [](const ConsoleConfig& c) -> std::string {
      return c.client_drop_kib < c.client_queue_kib ? "client_drop_kib must be at least client_queue_kib" : "";
    });
  }

  bool Serves(const std::string& topic) const {
    if (std::count(exclude.begin(), exclude.end(), topic)) return false;
    if (!topics.empty()) return std::count(topics.begin(), topics.end(), topic) > 0;
    return topic != topics::kPing.name && topic.rfind("clock/", 0) != 0;
  }
};

std::string SchemaName(const char* pubsub_name) {
  // "beatsync::idl::PoiMeasurement" -> "beatsync.idl.PoiMeasurement"
  std::string out;
  for (const char* p = pubsub_name; *p != '\0'; ++p) {
    if (p[0] == ':' && p[1] == ':') {
      out.push_back('.');
      ++p;
    } else {
      out.push_back(*p);
    }
  }
  return out;
}

std::string ContentType(const std::string& file) {
  auto ends = [&](const char* s) {
    const std::string e = s;
    return file.size() >= e.size() && file.compare(file.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  return "application/octet-stream";
}

// How each topic's samples become a channel's messages: the channel, the JSON of a sample.
struct TopicChannel {
  std::string topic;
  std::uint32_t channel = 0;
  bool is_frame = false;
  std::vector<recorder::Column> columns;
};

// The channels of every served topic and console/nodes, in the registry's order.
std::vector<TopicChannel> AddChannels(Hub& hub, const ConsoleConfig& cfg) {
  std::vector<TopicChannel> out;
  recorder::ForEachTopic([&](auto binding) {
    using Binding = decltype(binding);
    if (!cfg.Serves(binding.topic)) return;
    TopicChannel tc;
    tc.topic = binding.topic;
    tc.is_frame = binding.topic == topics::kUsFrame.name;
    tc.columns = console::JsonColumns(binding);
    console::foxglove::Channel c;
    c.topic = binding.topic;
    if (tc.is_frame) {
      c.schema_name = "foxglove.CompressedImage";
      c.schema = console::CompressedImageSchema().dump();
    } else {
      typename Binding::PubSub type;
      c.schema_name = SchemaName(type.getName());
      c.schema = console::RowSchema(c.schema_name, tc.columns).dump();
    }
    tc.channel = hub.AddChannel(c, tc.is_frame ? cfg.frame_rate_hz : cfg.max_rate_hz);
    out.push_back(std::move(tc));
  });
  console::foxglove::Channel nodes;
  nodes.topic = kNodesChannel;
  nodes.schema_name = "beatsync.ConsoleNodes";
  nodes.schema = json{{"title", "beatsync.ConsoleNodes"}, {"type", "object"}}.dump();
  hub.AddChannel(nodes, cfg.nodes_rate_hz * 2);
  return out;
}

// The web server in front of the hub; `extra` answers /api/ paths the page asks for.
struct Serving {
  std::atomic<console::WebServer*> server{nullptr};
  std::unique_ptr<Hub> hub;
  std::unique_ptr<console::WebServer> web;

  Serving(const NodeOptions& node, const json& metadata) {
    hub = std::make_unique<Hub>("beatsync-console " + node.name, metadata,
                                [this](console::ClientId c, std::string m, bool binary, bool is_data) {
                                  if (auto* s = server.load()) s->Send(c, std::move(m), binary, is_data);
                                });
  }
  void Listen(const ConsoleConfig& cfg, std::function<console::HttpReply(const std::string&)> api) {
    console::WebServerOptions o;
    o.address = cfg.address;
    o.port = cfg.port;
    o.limits.drop_data_above_bytes = static_cast<std::size_t>(cfg.client_queue_kib) * 1024;
    o.limits.disconnect_above_bytes = static_cast<std::size_t>(cfg.client_drop_kib) * 1024;
    console::WebServerHandlers h;
    h.on_http = [api](const std::string& resource) -> console::HttpReply {
      std::string path = resource.substr(0, resource.find('?'));
      if (path.rfind("/api/", 0) == 0) return api(resource);
      if (path == "/") path = "/index.html";
      const auto& files = console::WebFiles();
      auto it = files.find(path.substr(1));
      if (it == files.end()) return {404, "text/plain; charset=utf-8", "no " + path + " here\n"};
      return {200, ContentType(path), it->second};
    };
    h.on_open = [this](console::ClientId c) { hub->OnOpen(c); };
    h.on_text = [this](console::ClientId c, const std::string& t) { hub->OnText(c, t); };
    h.on_close = [this](console::ClientId c) { hub->OnClose(c); };
    web = std::make_unique<console::WebServer>(o, h);
    server.store(web.get());
    spdlog::info("console: http://{}:{}/ (and Foxglove at ws://{}:{}/)", cfg.address, web->port(), cfg.address,
                 web->port());
  }
  json Stats() const {
    std::lock_guard<std::mutex> lock(web_mutex);  // Stop takes the server away under it, then ends it
    if (!web) return json::object();
    const auto s = web->stats();
    return {{"clients", web->clients()},          {"clients_opened", s.clients_opened},
            {"clients_dropped", s.clients_dropped}, {"messages_sent", s.messages_sent},
            {"data_dropped", s.data_dropped},       {"bytes_sent", s.bytes_sent}};
  }
  // Stops serving before anything it reads from goes away.
  void Stop() {
    server.store(nullptr);
    std::unique_ptr<console::WebServer> gone;
    {
      std::lock_guard<std::mutex> lock(web_mutex);
      gone = std::move(web);
    }
    gone.reset();
  }
  mutable std::mutex web_mutex;  // Stats against Stop
};

console::HttpReply ApiReply(const json& j, int status = 200) {
  return {status, "application/json", j.dump()};
}

std::map<std::string, double> TopicDeadlines(const NodeOptions& node) {
  std::map<std::string, double> d;
  for (const auto& t : recorder::AllTopics())
    if (auto s = dds::ReaderProfileDeadlineS(node.DdsProfilesDir(), t)) d[t] = *s;
  return d;
}

// Feeds one sample to the node table and, if a client wants it, to its channel.
struct Feed {
  Hub& hub;
  const ConsoleConfig& cfg;
  std::mutex table_mutex;
  console::NodeHealthTable table;
  std::atomic<std::uint64_t> bad_frames{0};

  Feed(Hub& h, const ConsoleConfig& c, std::map<std::string, double> deadlines) : hub(h), cfg(c), table(std::move(deadlines)) {}

  template <typename Binding>
  void Sample(const Binding& binding, const TopicChannel& tc, const typename Binding::Sample& s,
              std::int64_t reception_ns, std::int64_t steady_ns) {
    {
      std::lock_guard<std::mutex> lock(table_mutex);
      table.OnSample(tc.topic, s.header().source_id(), s.header().stamp_published_ns(), reception_ns, steady_ns);
      if constexpr (std::is_same_v<typename Binding::Sample, idl::Health>)
        table.OnHealth(s.node(), recorder::ToString(s.status()), s.cpu_percent(), s.rss_kb(), s.host(), steady_ns);
    }
    if (!hub.Admit(tc.channel, steady_ns)) return;
    std::string payload;
    if constexpr (std::is_same_v<typename Binding::Sample, idl::UsFrame>) {
      try {
        payload = console::FrameToCompressedImage(s, reception_ns, {cfg.frame_max_width, cfg.jpeg_quality}).dump();
      } catch (const InputError& e) {
        if (bad_frames.fetch_add(1) == 0) spdlog::warn("console: {} (not shown; further ones counted)", e.what());
        return;
      }
    } else {
      payload = console::SampleToJson(binding, s, reception_ns, tc.columns).dump();
    }
    hub.Publish(tc.channel, static_cast<std::uint64_t>(reception_ns), payload, steady_ns);
  }

  // `table_ns`: the node table's time (steady live; the recording's in replay).
  void PublishNodes(std::int64_t table_ns, std::int64_t steady_ns, std::uint64_t time_ns, json console_stats) {
    const auto ch = hub.ChannelOf(kNodesChannel);
    if (!hub.Admit(ch, steady_ns)) return;
    json j;
    {
      std::lock_guard<std::mutex> lock(table_mutex);
      j = table.Summary(table_ns);
    }
    console_stats["bad_frames"] = bad_frames.load();
    j["console"] = std::move(console_stats);
    j["time_ns"] = time_ns;
    hub.Publish(ch, time_ns, j.dump(), steady_ns);
  }
};

int RunLive(const NodeOptions& node, const ConsoleConfig& cfg) {
  RealClock clock;
  // The address first: a port in use or a bad address ends the node before it joins DDS.
  Serving serving(node, {{"mode", "live"}, {"node", node.name}, {"domain", std::to_string(node.domain)}});
  const auto channels = AddChannels(*serving.hub, cfg);
  serving.Listen(cfg, [&](const std::string& resource) {
    if (resource.rfind("/api/info", 0) == 0) return ApiReply({{"mode", "live"}, {"node", node.name}, {"console", serving.Stats()}});
    return ApiReply({{"error", "no " + resource + " here"}}, 404);
  });
  Feed feed(*serving.hub, cfg, TopicDeadlines(node));
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  std::unique_ptr<dds::Participant> bulk_participant;
  const auto all = recorder::AllTopics();
  if (std::any_of(all.begin(), all.end(), [&](const std::string& t) {
        return cfg.Serves(t) && std::count(cfg.bulk_topics.begin(), cfg.bulk_topics.end(), t);
      })) {
    auto options = dds::ParticipantOptionsFor(node);
    options.name += ".bulk";
    const ScopedRtPriority priority(cfg.bulk_priority);  // its threads start now and inherit it
    bulk_participant = dds::Participant::Create(options);
  }
  dds::HealthPublisher health(*participant, node.name);

  std::vector<std::shared_ptr<void>> readers;
  recorder::ForEachTopic([&](auto binding) {
    using Binding = decltype(binding);
    auto it = std::find_if(channels.begin(), channels.end(), [&](const TopicChannel& t) { return t.topic == binding.topic; });
    if (it == channels.end()) return;
    const TopicChannel tc = *it;
    dds::ReaderOptions<typename Binding::PubSub> options;
    options.profile = "console/" + binding.topic;
    options.on_sample = [&feed, &clock, binding, tc](const typename Binding::Sample& s, const dds::ReceiveInfo& info) {
      feed.Sample(binding, tc, s, info.reception_ns != 0 ? info.reception_ns : clock.SystemNowNs(), clock.SteadyNowNs());
    };
    const bool bulk = bulk_participant && std::count(cfg.bulk_topics.begin(), cfg.bulk_topics.end(), binding.topic);
    readers.push_back(std::make_shared<dds::Reader<typename Binding::PubSub>>(bulk ? *bulk_participant : *participant,
                                                                              binding.topic, options));
  });
  health.Set(dds::NodeStatus::kOk, "serving " + cfg.address + ":" + std::to_string(serving.web->port()));
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / cfg.nodes_rate_hz));
  while (!Shutdown::Requested()) {
    Shutdown::WaitFor(period);
    const std::int64_t now = clock.SteadyNowNs();
    feed.PublishNodes(now, now, static_cast<std::uint64_t>(clock.SystemNowNs()), serving.Stats());
  }
  const auto stats = serving.Stats();
  readers.clear();  // nothing sends any more; then the server goes
  serving.Stop();
  spdlog::info("console: {} clients served, {} messages sent, {} data messages dropped, {} clients dropped",
               stats.value("clients_opened", std::uint64_t{0}), stats.value("messages_sent", std::uint64_t{0}),
               stats.value("data_dropped", std::uint64_t{0}), stats.value("clients_dropped", std::uint64_t{0}));
  return 0;
}

// --recording: one recorded message, when the recorder took it, on which channel; its payload
// (a frame's is made when it plays, from its row).
struct ReplayItem {
  std::int64_t reception_ns = 0;
  std::size_t topic = 0;  // index into the channels
  std::string source;
  std::int64_t published_ns = 0;
  std::string payload;
  std::int64_t frame_rowid = -1;
  std::optional<idl::Health> health;  // health samples: what the node table takes from them
};

std::string ColumnList(const std::vector<recorder::Column>& columns) {
  std::string out;
  for (const auto& c : columns) {
    if (!out.empty()) out.append(", ");
    out.append(1, '"').append(c.name).append(1, '"');
  }
  return out;
}

// The recording's samples of every served topic, by reception time.
std::vector<ReplayItem> LoadRecording(const recorder::SqliteReader& db, const std::vector<TopicChannel>& channels) {
  std::vector<ReplayItem> items;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const TopicChannel& tc = channels[i];
    const std::string table = recorder::TableName(tc.topic);
    if (!db.HasTable(table)) {
      spdlog::info("console: {} has no table {} ({} was not recorded)", db.path(), table, tc.topic);
      continue;
    }
    const std::size_t before = items.size();
    if (tc.is_frame) {
      db.Query("SELECT rowid, reception_ns, source_id, stamp_published_ns FROM " + table + " ORDER BY reception_ns",
               [&](const std::vector<recorder::Value>& v) {
                 ReplayItem it;
                 it.frame_rowid = recorder::AsInt(v[0]);
                 it.reception_ns = recorder::AsInt(v[1]);
                 it.topic = i;
                 it.source = recorder::AsText(v[2]);
                 it.published_ns = recorder::AsInt(v[3]);
                 items.push_back(std::move(it));
               });
    } else {
      const bool is_health = tc.topic == topics::kHealth.name;
      db.Query("SELECT " + ColumnList(tc.columns) + (is_health ? ", cdr" : "") + " FROM " + table + " ORDER BY reception_ns",
               [&](const std::vector<recorder::Value>& v) {
                 ReplayItem it;
                 const std::vector<recorder::Value> fields(v.begin(), v.begin() + static_cast<long>(tc.columns.size()));
                 const json j = console::RowToJson(tc.columns, fields);
                 it.reception_ns = j.value("reception_ns", std::int64_t{0});
                 it.topic = i;
                 it.source = j.value("source_id", std::string());
                 it.published_ns = j.value("stamp_published_ns", std::int64_t{0});
                 it.payload = j.dump();
                 if (is_health) {
                   idl::Health h;
                   recorder::TopicBinding<idl::HealthPubSubType>::Deserialize(
                       std::get<recorder::Blob>(v.back()), &h, db.path() + ": table " + table + " row " + std::to_string(items.size() - before + 1));
                   it.health = std::move(h);
                 }
                 items.push_back(std::move(it));
               });
    }
    spdlog::info("console: {} samples of {}", items.size() - before, tc.topic);
  }
  std::stable_sort(items.begin(), items.end(),
                   [](const ReplayItem& a, const ReplayItem& b) { return a.reception_ns < b.reception_ns; });
  return items;
}

// Plays the items at their recorded pace from a position the page can move.
class Player {
 public:
  Player(std::vector<ReplayItem> items, std::function<void(const ReplayItem&)> play, std::function<void(std::int64_t)> tick,
         std::function<void()> reset)
      : items_(std::move(items)), play_(std::move(play)), tick_(std::move(tick)), reset_(std::move(reset)) {
    start_ns_ = items_.empty() ? 0 : items_.front().reception_ns;
    end_ns_ = items_.empty() ? 0 : items_.back().reception_ns;
    anchor_pos_ = start_ns_;
    anchor_steady_ = Steady();
    thread_ = std::thread([this] { Loop(); });
  }
  ~Player() { Stop(); }
  // Plays no more (State and the controls still answer).
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  json State() {
    std::lock_guard<std::mutex> lock(mutex_);
    return {{"start_ns", start_ns_}, {"end_ns", end_ns_}, {"position_ns", PositionLocked()},
            {"playing", playing_},   {"speed", speed_},   {"samples", items_.size()}};
  }
  void Seek(std::int64_t t_ns) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      anchor_pos_ = std::clamp(t_ns, start_ns_, end_ns_);
      anchor_steady_ = Steady();
      next_ = static_cast<std::size_t>(
          std::lower_bound(items_.begin(), items_.end(), anchor_pos_,
                           [](const ReplayItem& a, std::int64_t t) { return a.reception_ns < t; }) -
          items_.begin());
      seeked_ = true;
    }
    cv_.notify_all();
  }
  void SetPlaying(bool playing) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      anchor_pos_ = PositionLocked();
      anchor_steady_ = Steady();
      if (playing && anchor_pos_ >= end_ns_) {  // play again from the start
        anchor_pos_ = start_ns_;
        next_ = 0;
        seeked_ = true;
      }
      playing_ = playing;
    }
    cv_.notify_all();
  }
  void SetSpeed(double speed) {
    std::lock_guard<std::mutex> lock(mutex_);
    anchor_pos_ = PositionLocked();
    anchor_steady_ = Steady();
    speed_ = speed;
  }
  std::int64_t Position() {
    std::lock_guard<std::mutex> lock(mutex_);
    return PositionLocked();
  }

 private:
  static std::int64_t Steady() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  std::int64_t PositionLocked() const {
    if (!playing_) return anchor_pos_;
    return std::min(end_ns_, anchor_pos_ + static_cast<std::int64_t>(static_cast<double>(Steady() - anchor_steady_) * speed_));
  }
  void Loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      cv_.wait_for(lock, std::chrono::milliseconds(5));
      if (stop_) break;
      if (seeked_) {
        seeked_ = false;
        lock.unlock();
        reset_();
        lock.lock();
        continue;
      }
      const std::int64_t pos = PositionLocked();
      std::vector<const ReplayItem*> due;
      while (next_ < items_.size() && items_[next_].reception_ns <= pos) due.push_back(&items_[next_++]);
      if (playing_ && pos >= end_ns_) {
        anchor_pos_ = end_ns_;
        playing_ = false;
      }
      lock.unlock();
      for (const auto* it : due) play_(*it);
      tick_(pos);
      lock.lock();
    }
  }

  std::vector<ReplayItem> items_;
  std::function<void(const ReplayItem&)> play_;
  std::function<void(std::int64_t)> tick_;
  std::function<void()> reset_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::int64_t start_ns_ = 0, end_ns_ = 0, anchor_pos_ = 0, anchor_steady_ = 0;
  double speed_ = 1.0;
  bool playing_ = true, stop_ = false, seeked_ = false;
  std::size_t next_ = 0;
  std::thread thread_;
};

// The value of `key` in a query string ("seek=1.5&x=y"), if there.
std::optional<std::string> QueryValue(const std::string& resource, const std::string& key) {
  const auto q = resource.find('?');
  if (q == std::string::npos) return std::nullopt;
  std::size_t at = q + 1;
  while (at <= resource.size()) {
    const auto amp = resource.find('&', at);
    const std::string part = resource.substr(at, amp == std::string::npos ? std::string::npos : amp - at);
    const auto eq = part.find('=');
    if (part.substr(0, eq) == key) return eq == std::string::npos ? std::string() : part.substr(eq + 1);
    if (amp == std::string::npos) break;
    at = amp + 1;
  }
  return std::nullopt;
}

int RunReplay(const NodeOptions& node, const ConsoleConfig& cfg, const std::string& path) {
  recorder::SqliteReader db(path);
  if (!db.HasTable("run")) throw InputError(path + ": no table 'run': not a beatsync recording");
  Serving serving(node, {{"mode", "replay"}, {"recording", path}});
  const auto channels = AddChannels(*serving.hub, cfg);
  auto items = LoadRecording(db, channels);
  if (items.empty()) throw InputError(path + ": none of the served topics has a sample");
  auto deadlines = TopicDeadlines(node);
  std::mutex feed_mutex;
  auto feed = std::make_unique<Feed>(*serving.hub, cfg, deadlines);
  Hub& hub = *serving.hub;
  RealClock clock;
  auto play = [&](const ReplayItem& it) {
    const TopicChannel& tc = channels[it.topic];
    std::lock_guard<std::mutex> lock(feed_mutex);
    {
      std::lock_guard<std::mutex> table_lock(feed->table_mutex);
      feed->table.OnSample(tc.topic, it.source, it.published_ns, it.reception_ns, it.reception_ns);
      if (it.health)
        feed->table.OnHealth(it.health->node(), recorder::ToString(it.health->status()), it.health->cpu_percent(),
                             it.health->rss_kb(), it.health->host(), it.reception_ns);
    }
    // The rate limit in wall time (what the viewer sees), whatever the speed or a seek back.
    const std::int64_t steady_ns = clock.SteadyNowNs();
    if (!hub.Admit(tc.channel, steady_ns)) return;
    if (it.frame_rowid >= 0) {
      try {
        idl::UsFrame frame;
        db.Query("SELECT cdr FROM us_frame WHERE rowid = " + std::to_string(it.frame_rowid), [&](const std::vector<recorder::Value>& v) {
          recorder::TopicBinding<idl::UsFramePubSubType>::Deserialize(std::get<recorder::Blob>(v[0]), &frame,
                                                                     path + ": us_frame row " + std::to_string(it.frame_rowid));
        });
        hub.Publish(tc.channel, static_cast<std::uint64_t>(it.reception_ns),
                    console::FrameToCompressedImage(frame, it.reception_ns, {cfg.frame_max_width, cfg.jpeg_quality}).dump(),
                    steady_ns);
      } catch (const InputError& e) {
        if (feed->bad_frames.fetch_add(1) == 0) spdlog::warn("console: {} (not shown; further ones counted)", e.what());
      }
      return;
    }
    hub.Publish(tc.channel, static_cast<std::uint64_t>(it.reception_ns), it.payload, steady_ns);
  };
  std::int64_t last_tick_steady = 0;
  auto tick = [&](std::int64_t pos) {
    const std::int64_t now = clock.SteadyNowNs();
    if (now - last_tick_steady < static_cast<std::int64_t>(1e9 / cfg.nodes_rate_hz)) return;
    last_tick_steady = now;
    hub.PublishTime(static_cast<std::uint64_t>(pos));
    std::lock_guard<std::mutex> lock(feed_mutex);
    feed->PublishNodes(pos, now, static_cast<std::uint64_t>(pos), serving.Stats());
  };
  auto reset = [&] {
    std::lock_guard<std::mutex> lock(feed_mutex);
    feed = std::make_unique<Feed>(*serving.hub, cfg, deadlines);
  };
  Player player(std::move(items), play, tick, reset);
  serving.Listen(cfg, [&](const std::string& resource) {
    if (resource.rfind("/api/info", 0) == 0)
      return ApiReply({{"mode", "replay"}, {"recording", path}, {"replay", player.State()}, {"console", serving.Stats()}});
    if (resource.rfind("/api/replay", 0) != 0) return ApiReply({{"error", "no " + resource + " here"}}, 404);
    try {
      if (auto v = QueryValue(resource, "seek_ns")) player.Seek(std::stoll(*v));
      if (auto v = QueryValue(resource, "speed")) {
        const double speed = std::stod(*v);
        if (!(speed > 0.0 && speed <= 100.0)) return ApiReply({{"error", "speed " + *v + " is outside (0, 100]"}}, 400);
        player.SetSpeed(speed);
      }
      if (QueryValue(resource, "play")) player.SetPlaying(true);
      if (QueryValue(resource, "pause")) player.SetPlaying(false);
    } catch (const std::exception&) {
      return ApiReply({{"error", "bad number in " + resource}}, 400);
    }
    return ApiReply(player.State());
  });
  while (!Shutdown::Requested()) Shutdown::WaitFor(std::chrono::milliseconds(100));
  player.Stop();  // nothing sends any more; then the server (whose page may still ask the player) goes
  serving.Stop();
  return 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-console: a live web view of the system, and a Foxglove WebSocket server"};
  NodeOptions node;
  std::string recording;
  AddNodeOptions(app, node, "console");
  app.add_option("--recording", recording,
                 "Play this recording (beatsync-recorder's SQLite file) instead of the live topics, with a time slider")
      ->check(CLI::ExistingFile);
  return RunProgram("beatsync-console", app, [&] {
    app.parse(argc, argv);
    StartNode(node);
    const auto cfg = LoadNodeConfig<ConsoleConfig>(node);
    if (PrintConfigIfAsked(node, cfg)) return 0;
    return recording.empty() ? RunLive(node, cfg) : RunReplay(node, cfg, recording);
  });
}
