#include "beatsync/console/hub.hpp"

#include <algorithm>
#include <chrono>

namespace beatsync::console {

Hub::Hub(std::string server_name, nlohmann::json metadata, Send send)
    : server_name_(std::move(server_name)), metadata_(std::move(metadata)), send_(std::move(send)) {}

std::uint32_t Hub::AddChannel(foxglove::Channel channel, double max_rate_hz) {
  std::lock_guard<std::mutex> lock(mutex_);
  channel.id = static_cast<std::uint32_t>(channels_.size() + 1);
  channels_.push_back(std::move(channel));
  decimators_.emplace_back(max_rate_hz);
  subscribers_.emplace_back();
  return channels_.back().id;
}

std::uint32_t Hub::ChannelOf(const std::string& topic) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& c : channels_)
    if (c.topic == topic) return c.id;
  return 0;
}

void Hub::OnOpen(ClientId client) {
  std::vector<foxglove::Channel> channels;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    clients_[client];
    channels = channels_;
  }
  const auto session = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  send_(client, foxglove::ServerInfo(server_name_, {"time"}, metadata_, session), false, false);
  send_(client, foxglove::Advertise(channels), false, false);
}

void Hub::OnText(ClientId client, const std::string& text) {
  std::string error;
  const auto m = foxglove::ParseClientMessage(text, &error);
  if (!m) {
    send_(client, foxglove::Status(foxglove::StatusLevel::kError, error), false, false);
    return;
  }
  std::vector<std::string> problems;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& subs = clients_[client];
    switch (m->kind) {
      case foxglove::ClientMessage::Kind::kSubscribe:
        for (const auto& s : m->subscriptions) {
          if (s.channel_id == 0 || s.channel_id > channels_.size()) {
            problems.push_back("subscribe: no channel " + std::to_string(s.channel_id));
            continue;
          }
          if (subs.count(s.id) > 0) {
            problems.push_back("subscribe: subscription id " + std::to_string(s.id) + " is in use (channel " +
                               std::to_string(subs[s.id]) + ")");
            continue;
          }
          subs[s.id] = s.channel_id;
          subscribers_[s.channel_id - 1].push_back({client, s.id, Decimator(s.max_rate_hz)});
        }
        break;
      case foxglove::ClientMessage::Kind::kUnsubscribe:
        for (const auto id : m->subscription_ids) {
          auto it = subs.find(id);
          if (it == subs.end()) {
            problems.push_back("unsubscribe: no subscription " + std::to_string(id));
            continue;
          }
          auto& list = subscribers_[it->second - 1];
          list.erase(std::remove_if(list.begin(), list.end(),
                                    [&](const Subscriber& x) { return x.client == client && x.subscription_id == id; }),
                     list.end());
          subs.erase(it);
        }
        break;
      case foxglove::ClientMessage::Kind::kOther:
        problems.push_back("op '" + m->op + "' is not served by this server");
        break;
    }
  }
  for (const auto& p : problems) send_(client, foxglove::Status(foxglove::StatusLevel::kWarning, p), false, false);
}

void Hub::OnClose(ClientId client) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = clients_.find(client);
  if (it == clients_.end()) return;
  for (const auto& [sub, channel] : it->second) {
    auto& list = subscribers_[channel - 1];
    list.erase(std::remove_if(list.begin(), list.end(), [&](const Subscriber& x) { return x.client == client; }),
               list.end());
  }
  clients_.erase(it);
}

bool Hub::Wanted(std::uint32_t channel_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return channel_id >= 1 && channel_id <= subscribers_.size() && !subscribers_[channel_id - 1].empty();
}

bool Hub::Admit(std::uint32_t channel_id, std::int64_t steady_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (channel_id < 1 || channel_id > subscribers_.size()) return false;
  const auto& subs = subscribers_[channel_id - 1];
  if (std::none_of(subs.begin(), subs.end(), [&](const Subscriber& s) { return s.limit.WouldAdmit(steady_ns); }))
    return false;
  return decimators_[channel_id - 1].Admit(steady_ns);
}

void Hub::Publish(std::uint32_t channel_id, std::uint64_t time_ns, const std::string& payload, std::int64_t steady_ns) {
  std::vector<std::pair<ClientId, std::uint32_t>> to;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (channel_id < 1 || channel_id > subscribers_.size()) return;
    for (auto& s : subscribers_[channel_id - 1])
      if (s.limit.Admit(steady_ns)) to.emplace_back(s.client, s.subscription_id);
    published_ += to.size();
  }
  for (const auto& [client, id] : to) send_(client, foxglove::MessageData(id, time_ns, payload), true, true);
}

void Hub::PublishTime(std::uint64_t time_ns) {
  std::vector<ClientId> to;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [c, subs] : clients_) to.push_back(c);
  }
  for (const auto c : to) send_(c, foxglove::Time(time_ns), true, true);
}

std::size_t Hub::clients() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return clients_.size();
}

std::uint64_t Hub::published() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return published_;
}

}  // namespace beatsync::console
