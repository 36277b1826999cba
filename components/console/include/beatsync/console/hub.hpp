// The console's Foxglove sessions: the channels it advertises, each client's subscriptions,
// and which client gets which message. A new client gets serverInfo and the advertise of every
// channel; a subscribe to an unknown channel, or a subscription id in use, is answered with a
// status warning that names it. A channel's message is encoded once and sent to each of its
// subscribers under that subscriber's id. Thread-safe; no socket (a Send function does the
// sending, the web server in the node, a recorder of calls in the tests).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "beatsync/console/foxglove.hpp"
#include "beatsync/console/send_policy.hpp"

namespace beatsync::console {

using ClientId = std::uint64_t;

class Hub {
 public:
  // Sends `message` to `client`; `binary` for Message Data and Time, `is_data` for a channel's
  // messages (which a client's bounded queue may drop).
  using Send = std::function<void(ClientId client, std::string message, bool binary, bool is_data)>;

  Hub(std::string server_name, nlohmann::json metadata, Send send);

  // Adds a channel (before clients come); its id is the next one from 1. `max_rate_hz`: at
  // most that many messages a second go out on it (0: all).
  std::uint32_t AddChannel(foxglove::Channel channel, double max_rate_hz);
  const std::vector<foxglove::Channel>& channels() const { return channels_; }
  // The id of the channel of `topic` (0: none).
  std::uint32_t ChannelOf(const std::string& topic) const;

  void OnOpen(ClientId client);
  void OnText(ClientId client, const std::string& text);
  void OnClose(ClientId client);

  // Whether any client subscribes to `channel_id` now (so the caller can skip encoding).
  bool Wanted(std::uint32_t channel_id) const;
  // Whether a message on `channel_id` at `steady_ns` passes the channel's rate limit and some
  // subscriber's own (maxRateHz); if it does, the channel's slot is taken (encode, then call
  // Publish with the same time). False when nobody subscribes.
  bool Admit(std::uint32_t channel_id, std::int64_t steady_ns);
  // Sends `payload`, stamped `time_ns`, to every subscriber of the channel whose own rate
  // limit lets a message at `steady_ns` through.
  void Publish(std::uint32_t channel_id, std::uint64_t time_ns, const std::string& payload, std::int64_t steady_ns);
  // Sends a Time message (the replay's clock) to every client.
  void PublishTime(std::uint64_t time_ns);

  std::size_t clients() const;
  std::uint64_t published() const;  // messages handed to Send

 private:
  struct Subscriber {
    ClientId client;
    std::uint32_t subscription_id;
    Decimator limit;  // its own maxRateHz
  };
  std::string server_name_;
  nlohmann::json metadata_;
  Send send_;
  std::vector<foxglove::Channel> channels_;
  mutable std::mutex mutex_;
  std::vector<Decimator> decimators_;                       // by channel id - 1
  std::vector<std::vector<Subscriber>> subscribers_;        // by channel id - 1
  std::map<ClientId, std::map<std::uint32_t, std::uint32_t>> clients_;  // subscription id -> channel id
  std::uint64_t published_ = 0;
};

}  // namespace beatsync::console
