#include "beatsync/console/foxglove.hpp"

#include <cstring>

namespace beatsync::console::foxglove {

using nlohmann::json;

namespace {

void PutLe(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

std::uint64_t GetLe(std::string_view in, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(in[at + i])) << (8 * i);
  return v;
}

// An unsigned 32-bit field of `o`, or an error naming it.
bool GetId(const json& o, const char* key, const std::string& where, std::uint32_t* out, std::string* error) {
  auto it = o.find(key);
  if (it == o.end()) {
    *error = where + ": no '" + key + "'";
    return false;
  }
  if (!it->is_number_unsigned() || it->get<std::uint64_t>() > 0xFFFFFFFFull) {
    *error = where + ": '" + key + "' is not an unsigned 32-bit integer (" + it->dump() + ")";
    return false;
  }
  *out = it->get<std::uint32_t>();
  return true;
}

}  // namespace

std::string ServerInfo(const std::string& name, const std::vector<std::string>& capabilities, const json& metadata,
                       const std::string& session_id) {
  json j = {{"op", "serverInfo"},
            {"name", name},
            {"capabilities", capabilities},
            {"supportedEncodings", json::array()},
            {"metadata", metadata.is_null() ? json::object() : metadata},
            {"sessionId", session_id}};
  return j.dump();
}

std::string Advertise(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string Status(StatusLevel level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump();
}

std::string MessageData(std::uint32_t subscription_id, std::uint64_t receive_time_ns, std::string_view payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back(static_cast<char>(kOpMessageData));
  PutLe(out, subscription_id, 4);
  PutLe(out, receive_time_ns, 8);
  out.append(payload);
  return out;
}

std::string Time(std::uint64_t time_ns) {
  std::string out;
  out.push_back(static_cast<char>(kOpTime));
  PutLe(out, time_ns, 8);
  return out;
}

std::optional<ClientMessage> ParseClientMessage(std::string_view text, std::string* error) {
  json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    *error = "client message is not JSON: " + std::string(text.substr(0, 80));
    return std::nullopt;
  }
  if (!j.is_object() || !j.contains("op") || !j["op"].is_string()) {
    *error = "client message has no string 'op': " + std::string(text.substr(0, 80));
    return std::nullopt;
  }
  ClientMessage m;
  m.op = j["op"].get<std::string>();
  if (m.op == "subscribe") {
    m.kind = ClientMessage::Kind::kSubscribe;
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array()) {
      *error = "subscribe: 'subscriptions' is not an array";
      return std::nullopt;
    }
    for (std::size_t i = 0; i < j["subscriptions"].size(); ++i) {
      const json& s = j["subscriptions"][i];
      const std::string where = "subscribe: subscriptions[" + std::to_string(i) + "]";
      if (!s.is_object()) {
        *error = where + " is not an object";
        return std::nullopt;
      }
      Subscription sub;
      if (!GetId(s, "id", where, &sub.id, error) || !GetId(s, "channelId", where, &sub.channel_id, error))
        return std::nullopt;
      if (auto r = s.find("maxRateHz"); r != s.end()) {
        if (!r->is_number() || r->get<double>() < 0.0) {
          *error = where + ": 'maxRateHz' is not a number >= 0 (" + r->dump() + ")";
          return std::nullopt;
        }
        sub.max_rate_hz = r->get<double>();
      }
      m.subscriptions.push_back(sub);
    }
  } else if (m.op == "unsubscribe") {
    m.kind = ClientMessage::Kind::kUnsubscribe;
    if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array()) {
      *error = "unsubscribe: 'subscriptionIds' is not an array";
      return std::nullopt;
    }
    for (std::size_t i = 0; i < j["subscriptionIds"].size(); ++i) {
      const json& id = j["subscriptionIds"][i];
      if (!id.is_number_unsigned() || id.get<std::uint64_t>() > 0xFFFFFFFFull) {
        *error = "unsubscribe: subscriptionIds[" + std::to_string(i) + "] is not an unsigned 32-bit integer (" +
                 id.dump() + ")";
        return std::nullopt;
      }
      m.subscription_ids.push_back(id.get<std::uint32_t>());
    }
  }
  return m;
}

std::optional<MessageDataFrame> ParseMessageData(std::string_view bytes, std::string* error) {
  if (bytes.size() < 13) {
    *error = "binary message of " + std::to_string(bytes.size()) + " bytes: a Message Data frame has at least 13";
    return std::nullopt;
  }
  if (static_cast<std::uint8_t>(bytes[0]) != kOpMessageData) {
    *error = "binary message with opcode " + std::to_string(static_cast<std::uint8_t>(bytes[0])) +
             " at byte 0, not Message Data (1)";
    return std::nullopt;
  }
  MessageDataFrame f;
  f.subscription_id = static_cast<std::uint32_t>(GetLe(bytes, 1, 4));
  f.receive_time_ns = GetLe(bytes, 5, 8);
  f.payload.assign(bytes.substr(13));
  return f;
}

}  // namespace beatsync::console::foxglove
