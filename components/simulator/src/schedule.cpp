#include "beatsync/simulator/schedule.hpp"

namespace beatsync::sim {

std::pair<SimEvent, double> NextEvent(const SimEventTimes& t, double end_s) {
  std::pair<SimEvent, double> next{SimEvent::kTruth, t.truth};
  // Strictly earlier wins: ties keep the earlier kind in this order.
  for (const auto& [kind, time] : {std::pair{SimEvent::kEcgBlock, t.ecg_block}, std::pair{SimEvent::kAcquisition, t.acquisition},
                                   std::pair{SimEvent::kRelease, t.release}})
    if (time < next.second) next = {kind, time};
  if (next.second >= end_s) return {SimEvent::kEnd, end_s};
  return next;
}

}  // namespace beatsync::sim
