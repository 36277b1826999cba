#include "beatsync/common/dds/clock_sync.hpp"

#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/error.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/pi_mutex.hpp"
#include "beatsync/idl/DiagnosticsPubSubTypes.h"
#include "beatsync/idl/topics.hpp"

namespace beatsync::dds {

std::string ThisHost() {
  const char* env = std::getenv("BEATSYNC_HOST");
  if (env != nullptr && *env != '\0') return env;
  char name[256] = {0};
  if (gethostname(name, sizeof name - 1) != 0) return "localhost";
  return name;
}

struct ClockSync::Impl {
  const Clock& clock;
  std::string node;
  std::string host;
  ClockSyncOptions options;
  Writer<idl::ClockRequestPubSubType> request_writer;
  Writer<idl::ClockReplyPubSubType> reply_writer;
  mutable PiMutex mutex;  // read from the listener threads and the nodes' own (real-time) threads
  std::map<std::string, std::string> host_of;                // node -> host
  std::map<std::string, ClockOffsetEstimator> estimators;    // other host -> its exchanges
  mutable std::set<std::string> wanted;                      // other hosts whose stamps were read
  std::map<std::string, std::size_t> next_responder;         // other host -> whose turn it is to answer
  mutable std::set<std::string> warned_hosts;
  mutable std::atomic<std::uint64_t> uncorrected{0};
  std::mutex stop_mutex;
  std::condition_variable stop_cv;
  bool stop = false;
  // Readers last: their callbacks use everything above.
  std::unique_ptr<Reader<idl::ClockRequestPubSubType>> request_reader;
  std::unique_ptr<Reader<idl::ClockReplyPubSubType>> reply_reader;
  std::thread thread;

  Impl(Participant& p, const std::string& n, const Clock& c, ClockSyncOptions o, std::string h)
      : clock(c),
        node(n),
        host(std::move(h)),
        options(o),
        request_writer(p, topics::kClockRequest, c, {n, "", {}}),
        reply_writer(p, topics::kClockReply, c, {n, "", {}}) {
    host_of[node] = host;
  }

  void OnRequest(const idl::ClockRequest& q) {
    const std::int64_t t2 = clock.SystemNowNs();
    if (q.responder() != node) return;
    {
      std::lock_guard<PiMutex> lock(mutex);
      host_of[q.header().source_id()] = q.requester_host();
    }
    idl::ClockReply r;
    r.requester(q.header().source_id());
    r.responder_host(host);
    r.t1_ns(q.t1_ns());
    r.t2_ns(t2);
    r.header().stamp_acquired_ns(t2);
    r.t3_ns(clock.SystemNowNs());
    reply_writer.Write(r);
  }

  void OnReply(const idl::ClockReply& r) {
    const std::int64_t t4 = clock.SystemNowNs();
    if (r.requester() != node || r.responder_host() == host) return;
    std::lock_guard<PiMutex> lock(mutex);
    host_of[r.header().source_id()] = r.responder_host();
    auto it = estimators.find(r.responder_host());
    if (it == estimators.end()) it = estimators.emplace(r.responder_host(), ClockOffsetEstimator(options.estimator)).first;
    it->second.Add({r.t1_ns(), r.t2_ns(), r.t3_ns(), t4});
  }

  void Tick() {
    // Whom to ask: per other host wanted, its nodes in turn (a dead one costs one exchange).
    std::vector<std::string> ask;
    {
      std::lock_guard<PiMutex> lock(mutex);
      std::map<std::string, std::vector<std::string>> nodes_of;
      for (const auto& [n, h] : host_of)
        if (h != host && (options.measure_every_host || wanted.count(h))) nodes_of[h].push_back(n);
      for (const auto& [h, nodes] : nodes_of) ask.push_back(nodes[next_responder[h]++ % nodes.size()]);
    }
    for (const auto& responder : ask) {
      idl::ClockRequest q;
      q.responder(responder);
      q.requester_host(host);
      q.t1_ns(clock.SystemNowNs());
      q.header().stamp_acquired_ns(q.t1_ns());
      request_writer.Write(q);
    }
  }
};

ClockSync::ClockSync(Participant& participant, const std::string& node_name, const Clock& clock, ClockSyncOptions options,
                     std::string host) {
  const std::string error = options.estimator.Validate();
  if (error.empty() && !(options.request_rate_hz > 0 && options.request_rate_hz <= 100))
    throw InputError("clock sync: request_rate_hz " + std::to_string(options.request_rate_hz) + " must be in (0, 100]");
  if (!error.empty()) throw InputError("clock sync: estimator " + error);
  impl_ = std::make_unique<Impl>(participant, node_name, clock, options, std::move(host));
  Impl* impl = impl_.get();
  ReaderOptions<idl::ClockRequestPubSubType> ro;
  ro.on_sample = [impl](const idl::ClockRequest& q, const ReceiveInfo&) { impl->OnRequest(q); };
  impl->request_reader = std::make_unique<Reader<idl::ClockRequestPubSubType>>(participant, topics::kClockRequest, ro);
  ReaderOptions<idl::ClockReplyPubSubType> rr;
  rr.on_sample = [impl](const idl::ClockReply& r, const ReceiveInfo&) { impl->OnReply(r); };
  impl->reply_reader = std::make_unique<Reader<idl::ClockReplyPubSubType>>(participant, topics::kClockReply, rr);
  impl->thread = std::thread([impl] {
    // At the node's (inherited) priority, not normal scheduling: a write takes the readers'
    // shared-memory port locks, and a normal thread preempted while holding one would hold
    // up every real-time writer to that port (docs/results.md: two carts, clock offsets).
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / impl->options.request_rate_hz));
    std::unique_lock<std::mutex> lock(impl->stop_mutex);
    while (!impl->stop) {
      lock.unlock();
      impl->Tick();
      lock.lock();
      impl->stop_cv.wait_for(lock, period, [impl] { return impl->stop; });
    }
  });
}

ClockSync::~ClockSync() {
  {
    std::lock_guard<std::mutex> lock(impl_->stop_mutex);
    impl_->stop = true;
  }
  impl_->stop_cv.notify_all();
  impl_->thread.join();
  impl_->request_reader.reset();
  impl_->reply_reader.reset();
}

const std::string& ClockSync::host() const { return impl_->host; }

void ClockSync::NotePeer(const std::string& node, const std::string& host) {
  if (node.empty() || host.empty()) return;
  std::lock_guard<PiMutex> lock(impl_->mutex);
  impl_->host_of[node] = host;
}

std::int64_t ClockSync::SourceOffsetNs(const std::string& source_id) const {
  std::lock_guard<PiMutex> lock(impl_->mutex);
  const auto h = impl_->host_of.find(source_id);
  if (h == impl_->host_of.end()) {
    ++impl_->uncorrected;
    return 0;
  }
  if (h->second == impl_->host) return 0;
  impl_->wanted.insert(h->second);
  const auto e = impl_->estimators.find(h->second);
  const auto est = e == impl_->estimators.end() ? std::nullopt : e->second.Estimate();
  if (!est) {
    ++impl_->uncorrected;
    if (impl_->warned_hosts.insert(h->second).second)
      spdlog::warn("clock sync: no clock offset to host '{}' yet: stamps of its nodes (first: '{}') are taken as they are",
                   h->second, source_id);
    return 0;
  }
  return est->offset_ns;
}

std::string ClockSync::HostOf(const std::string& node) const {
  std::lock_guard<PiMutex> lock(impl_->mutex);
  const auto h = impl_->host_of.find(node);
  return h == impl_->host_of.end() ? "" : h->second;
}

std::optional<ClockOffsetEstimate> ClockSync::OffsetToHost(const std::string& host) const {
  std::lock_guard<PiMutex> lock(impl_->mutex);
  const auto e = impl_->estimators.find(host);
  return e == impl_->estimators.end() ? std::nullopt : e->second.Estimate();
}

std::map<std::string, ClockOffsetEstimate> ClockSync::Offsets() const {
  std::lock_guard<PiMutex> lock(impl_->mutex);
  std::map<std::string, ClockOffsetEstimate> out;
  for (const auto& [h, e] : impl_->estimators)
    if (auto est = e.Estimate()) out[h] = *est;
  return out;
}

std::uint64_t ClockSync::uncorrected_samples() const { return impl_->uncorrected.load(); }

}  // namespace beatsync::dds
