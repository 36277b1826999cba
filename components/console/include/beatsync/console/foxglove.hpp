// The Foxglove WebSocket protocol, v1 (subprotocol "foxglove.websocket.v1"), the part a live
// view needs: the server's serverInfo, advertise and status text messages, the clients'
// subscribe and unsubscribe, and the binary Message Data frame (opcode 0x01, uint32
// subscription id, uint64 receive time in ns, payload; little endian). Pure: bytes and JSON in,
// bytes and JSON out, no socket. The client side (ParseMessageData) serves the tests and any
// C++ client.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace beatsync::console::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::uint8_t kOpMessageData = 0x01;
inline constexpr std::uint8_t kOpTime = 0x02;

// One channel a server advertises: a topic, its encoding and its schema.
struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding = "json";            // how each message's payload is encoded
  std::string schema_name;                  // e.g. "beatsync.PoiMeasurement"
  std::string schema;                       // the schema text (a JSON schema for encoding json)
  std::string schema_encoding = "jsonschema";
};

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

// Server -> client, text.
std::string ServerInfo(const std::string& name, const std::vector<std::string>& capabilities,
                       const nlohmann::json& metadata, const std::string& session_id);
std::string Advertise(const std::vector<Channel>& channels);
std::string Status(StatusLevel level, const std::string& message);

// Server -> client, binary: one message of a subscription.
std::string MessageData(std::uint32_t subscription_id, std::uint64_t receive_time_ns, std::string_view payload);
// Server -> client, binary: the server's clock (replay's time), ns.
std::string Time(std::uint64_t time_ns);

// Client -> server, text, parsed. A message that is not one of these is an error naming what
// is wrong (not JSON, no op, a field missing or of the wrong type), never a crash.
struct Subscription {
  std::uint32_t id = 0;
  std::uint32_t channel_id = 0;
  // beatsync's extension (optional "maxRateHz" in a subscription; Foxglove's own client sends
  // none): at most this many messages a second on this subscription, 0 for all. A page that
  // redraws at 25 Hz asks for 100 Hz streams at 25 Hz and saves its browser the rest.
  double max_rate_hz = 0.0;
};
struct ClientMessage {
  enum class Kind { kSubscribe, kUnsubscribe, kOther };
  Kind kind = Kind::kOther;
  std::string op;                                // as sent; kOther: an op this server does not serve
  std::vector<Subscription> subscriptions;       // kSubscribe
  std::vector<std::uint32_t> subscription_ids;   // kUnsubscribe
};
// nullopt and `error` set when `text` is not a well-formed client message.
std::optional<ClientMessage> ParseClientMessage(std::string_view text, std::string* error);

// Client side: a Message Data frame's parts (nullopt and `error` set if it is not one).
struct MessageDataFrame {
  std::uint32_t subscription_id = 0;
  std::uint64_t receive_time_ns = 0;
  std::string payload;
};
std::optional<MessageDataFrame> ParseMessageData(std::string_view bytes, std::string* error);

}  // namespace beatsync::console::foxglove
