// The ECG detector's revision rule (ecg_wave.hpp: a QRS with revises_previous replaces the
// previous QRS, which was another wave), applied in one place for every consumer:
//   QrsSequence<T>: the QRS a consumer keeps (times, events), a revision replacing the last;
//   RevisableState<S>: state a consumer derives from each QRS (RR history, period, irregularity),
//     restored to what it was before the revised QRS when a revision comes.
#pragma once

#include <cstddef>
#include <deque>
#include <limits>
#include <optional>

namespace beatsync {

template <typename T>
class QrsSequence {
 public:
  // Keeps the newest `capacity` (the oldest go first).
  explicit QrsSequence(std::size_t capacity = std::numeric_limits<std::size_t>::max()) : capacity_(capacity) {}

  // Adds a QRS; with revises_previous it replaces the last one kept (if any). Returns whether it
  // replaced one. dropped_oldest() then says how many the capacity pushed out.
  bool Add(const T& value, bool revises_previous) {
    const bool replaced = revises_previous && !items_.empty();
    if (replaced) items_.pop_back();
    items_.push_back(value);
    dropped_ = 0;
    while (items_.size() > capacity_) {
      items_.pop_front();
      ++dropped_;
    }
    return replaced;
  }
  const std::deque<T>& items() const { return items_; }
  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  const T& back() const { return items_.back(); }
  const T& operator[](std::size_t i) const { return items_[i]; }
  typename std::deque<T>::const_iterator begin() const { return items_.begin(); }
  typename std::deque<T>::const_iterator end() const { return items_.end(); }
  std::size_t dropped_oldest() const { return dropped_; }  // by the last Add

 private:
  std::size_t capacity_;
  std::deque<T> items_;
  std::size_t dropped_ = 0;
};

template <typename State>
class RevisableState {
 public:
  explicit RevisableState(State initial = State{}) : current_(std::move(initial)) {}

  // Before a QRS updates the state: a revision first restores the state from before the QRS it
  // revises; then the state is remembered, so that this QRS can be revised in turn.
  void BeforeQrs(bool revises_previous) {
    if (revises_previous && before_) current_ = *before_;
    before_ = current_;
  }
  State& operator*() { return current_; }
  const State& operator*() const { return current_; }
  State* operator->() { return &current_; }
  const State* operator->() const { return &current_; }

 private:
  State current_;
  std::optional<State> before_;
};

}  // namespace beatsync
