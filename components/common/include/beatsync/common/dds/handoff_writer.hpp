// A Writer that writes from a thread of its own, so that the loop that posts a sample never
// waits on Fast DDS. A Fast DDS 2.9 write can wait for 1 s: a write that meets the
// shared-memory port of a process killed while it held the port's lock waits out the lock's
// timeout (1000 ms, compiled into the library), and every writer of the participant waits
// behind it for the participant's send lock (docs/results.md, "A write that waits"). A robot
// whose control loop waited with it would hold its last command for that second.
//
// Post() copies the sample into a bounded queue and returns; the thread writes the queue in
// order. A thread a few periods late (a 1 kHz sysid run on a loaded host) loses nothing. A
// thread held in a write loses the oldest posts beyond `capacity` (dropped() counts them):
// the readers of a state want the newest, not a backlog of stale ones. A dropped sample takes
// no sequence number, so the readers see no gap, as for a sample never written.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <thread>
#include <utility>

#include "beatsync/common/dds/writer.hpp"

namespace beatsync::dds {

template <typename PubSubT>
class HandoffWriter {
 public:
  using Sample = typename PubSubT::type;

  static constexpr std::size_t kDefaultCapacity = 16;  // posts held while the thread writes

  // The writer is made here, the thread started: the thread has the caller's scheduling.
  HandoffWriter(Participant& participant, const Topic<PubSubT>& topic, const Clock& clock, WriterOptions options,
                std::size_t capacity = kDefaultCapacity)
      : writer_(participant, topic, clock, std::move(options)),
        capacity_(capacity < 1 ? 1 : capacity),
        thread_([this] { Run(); }) {}
  // Writes what is still queued, then ends the thread (after the write it is in, if any).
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
      if (queue_.size() >= capacity_) {
        queue_.pop_front();
        dropped_.fetch_add(1, std::memory_order_relaxed);
      }
      queue_.push_back(sample);
    }
    posted_.fetch_add(1, std::memory_order_relaxed);
    cv_.notify_one();
  }

  std::uint64_t posted() const { return posted_.load(std::memory_order_relaxed); }
  // Posts dropped unwritten, the oldest first, when the queue was full.
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  // Writes begun (samples the thread took from the queue), and done (returned from Fast DDS).
  std::uint64_t taken() const { return taken_.load(std::memory_order_relaxed); }
  std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }
  const std::string& topic() const { return writer_.topic(); }
  int matched() const { return writer_.matched(); }

 private:
  void Run() {
    Sample sample;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      cv_.wait(lock, [this] { return !queue_.empty() || stop_; });
      if (queue_.empty()) return;  // stopped, nothing left to write
      std::swap(sample, queue_.front());
      queue_.pop_front();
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
  const std::size_t capacity_;
  std::deque<Sample> queue_;
  bool stop_ = false;
  std::atomic<std::uint64_t> posted_{0}, dropped_{0}, taken_{0}, written_{0};
  std::thread thread_;  // last: started once the rest is made
};

}  // namespace beatsync::dds
