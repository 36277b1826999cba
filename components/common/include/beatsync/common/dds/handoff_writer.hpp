// A Writer that writes from a thread of its own, so that the loop that posts a sample never
// waits on Fast DDS. A Fast DDS 2.9 write can wait for 1 s: a write that meets the
// shared-memory port of a process killed while it held the port's lock waits out the lock's
// timeout (1000 ms, compiled into the library), and every writer of the participant waits
// behind it for the participant's send lock (docs/results.md, "A write that waits"). A robot
// whose control loop waited with it would hold its last command for that second.
//
// Post() copies the sample into a one-sample slot and returns. While the thread is still in a
// write, a newer post replaces the unsent one (replaced() counts them): the readers of a state
// want the latest, not a backlog of stale ones. A replaced sample takes no sequence number, so
// the readers see no gap, as for a sample never written.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <utility>

#include "beatsync/common/dds/writer.hpp"

namespace beatsync::dds {

template <typename PubSubT>
class HandoffWriter {
 public:
  using Sample = typename PubSubT::type;

  // The writer is made here, the thread started: the thread has the caller's scheduling.
  HandoffWriter(Participant& participant, const Topic<PubSubT>& topic, const Clock& clock, WriterOptions options)
      : writer_(participant, topic, clock, std::move(options)), thread_([this] { Run(); }) {}
  // Writes what is still in the slot, then ends the thread (after the write it is in, if any).
  ~HandoffWriter() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_one();
    thread_.join();
  }
  HandoffWriter(const HandoffWriter&) = delete;
  HandoffWriter& operator=(const HandoffWriter&) = delete;

  // Hands the sample over; never waits on a write. The caller sets header.stamp_acquired_ns;
  // the writer stamps seq, source_id and stamp_published_ns when it writes.
  void Post(const Sample& sample) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_) replaced_.fetch_add(1, std::memory_order_relaxed);
      slot_ = sample;
      pending_ = true;
    }
    posted_.fetch_add(1, std::memory_order_relaxed);
    cv_.notify_one();
  }

  std::uint64_t posted() const { return posted_.load(std::memory_order_relaxed); }
  // Posts replaced by a newer one before the thread could write them.
  std::uint64_t replaced() const { return replaced_.load(std::memory_order_relaxed); }
  // Writes begun (samples the thread took from the slot), and done (returned from Fast DDS).
  std::uint64_t taken() const { return taken_.load(std::memory_order_relaxed); }
  std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }
  const std::string& topic() const { return writer_.topic(); }
  int matched() const { return writer_.matched(); }

 private:
  void Run() {
    Sample sample;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      cv_.wait(lock, [this] { return pending_ || stop_; });
      if (!pending_) return;  // stopped, nothing left to write
      std::swap(sample, slot_);
      pending_ = false;
      taken_.fetch_add(1, std::memory_order_relaxed);
      lock.unlock();
      writer_.Write(sample);
      written_.fetch_add(1, std::memory_order_relaxed);
      lock.lock();
    }
  }

  Writer<PubSubT> writer_;
  std::mutex mutex_;
  std::condition_variable cv_;
  Sample slot_;
  bool pending_ = false;
  bool stop_ = false;
  std::atomic<std::uint64_t> posted_{0}, replaced_{0}, taken_{0}, written_{0};
  std::thread thread_;  // last: started once the rest is made
};

}  // namespace beatsync::dds
