#include "beatsync/common/dds/health.hpp"

#include <sys/resource.h>

#include <condition_variable>
#include <fstream>

#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/idl/DiagnosticsPubSubTypes.h"
#include "beatsync/idl/topics.hpp"

namespace beatsync::dds {

namespace {
double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
unsigned long long RssKb() {
  std::ifstream statm("/proc/self/statm");
  unsigned long long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4;  // 4 KiB pages
}
idl::NodeStatusKind ToIdl(NodeStatus s) {
  switch (s) {
    case NodeStatus::kStarting: return idl::NODE_STARTING;
    case NodeStatus::kOk: return idl::NODE_OK;
    case NodeStatus::kDegraded: return idl::NODE_DEGRADED;
    case NodeStatus::kFailed: return idl::NODE_FAILED;
    case NodeStatus::kStopping: return idl::NODE_STOPPING;
  }
  return idl::NODE_FAILED;
}
}  // namespace

struct HealthPublisher::Impl {
  RealClock clock;
  Writer<idl::HealthPubSubType> writer;
  // Every node also reads health: each node's host, for the clock sync; and so that each node's health samples open every other
  // participant's shared-memory port while the nodes start. Fast DDS 2.9 opens a port on the
  // first sample sent to it, and the opening can sleep 333 ms in its healthy check
  // (healthy_check_timeout_ms / 3, eProsima/Fast-DDS#6535): when that first sample was the
  // robot's first state or the first POI at the start of the run, the stream stopped for a
  // third of a second (docs/results.md). The samples themselves are not used.
  ClockSync clocks;  // before peers: their samples tell it each node's host
  Reader<idl::HealthPubSubType> peers;
  std::string name;
  std::int64_t period_ns;
  std::mutex mutex;
  std::condition_variable cv;
  bool stop = false;
  NodeStatus status = NodeStatus::kStarting;
  std::string detail;
  std::thread thread;
  Impl(Participant& p, const std::string& n, double rate_hz, ClockSyncOptions clock_sync)
      : writer(p, topics::kHealth, clock, {n, "", {}}),
        clocks(p, n, clock, clock_sync),
        peers(p, topics::kHealth, PeerOptions(this)),
        name(n),
        period_ns(static_cast<std::int64_t>(1e9 / rate_hz)) {}
  // Each node's host, for the clock sync.
  static ReaderOptions<idl::HealthPubSubType> PeerOptions(Impl* self) {
    ReaderOptions<idl::HealthPubSubType> o;
    o.on_sample = [self](const idl::Health& h, const ReceiveInfo&) { self->clocks.NotePeer(h.node(), h.host()); };
    return o;
  }

  void Publish(double cpu_percent) {
    idl::Health h;
    {
      std::lock_guard<std::mutex> lock(mutex);
      h.status(ToIdl(status));
      h.detail(detail);
    }
    h.node(name);
    h.cpu_percent(cpu_percent);
    h.rss_kb(RssKb());
    h.host(clocks.host());
    for (const auto& [host, est] : clocks.Offsets()) {
      idl::HostClockOffset o;
      o.host(host);
      o.offset_ns(est.offset_ns);
      o.delay_ns(est.delay_ns);
      o.exchanges(static_cast<std::uint32_t>(est.exchanges));
      h.clock_offsets().push_back(o);
    }
    h.header().stamp_acquired_ns(clock.SystemNowNs());
    writer.Write(h);
  }
};

HealthPublisher::HealthPublisher(Participant& participant, const std::string& node_name, double rate_hz,
                                 ClockSyncOptions clock_sync)
    : impl_(std::make_unique<Impl>(participant, node_name, rate_hz, clock_sync)) {
  impl_->thread = std::thread([this] {
    double cpu_last = CpuSeconds();
    std::int64_t wall_last = impl_->clock.SteadyNowNs();
    std::unique_lock<std::mutex> lock(impl_->mutex);
    while (!impl_->stop) {
      lock.unlock();
      const double cpu = CpuSeconds();
      const std::int64_t wall = impl_->clock.SteadyNowNs();
      // CPU time advances in scheduler ticks: over less than half a period (the first sample,
      // a wake-up right after a stall) the ratio is noise, so the previous figure stands.
      if (wall - wall_last >= impl_->period_ns / 2) {
        cpu_percent_ = 100.0 * (cpu - cpu_last) / NsToSeconds(wall - wall_last);
        cpu_last = cpu;
        wall_last = wall;
      }
      impl_->Publish(cpu_percent_.load());
      lock.lock();
      impl_->cv.wait_for(lock, std::chrono::nanoseconds(impl_->period_ns), [&] { return impl_->stop; });
    }
  });
}

HealthPublisher::~HealthPublisher() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->stop = true;
    impl_->status = NodeStatus::kStopping;
  }
  impl_->cv.notify_all();
  impl_->thread.join();
  impl_->Publish(cpu_percent_.load());
}

const ClockSync& HealthPublisher::clocks() const { return impl_->clocks; }

void HealthPublisher::Set(NodeStatus status, const std::string& detail) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->status = status;
  impl_->detail = detail;
}

}  // namespace beatsync::dds
