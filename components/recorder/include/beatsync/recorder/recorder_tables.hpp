// The recorder's own tables beside the topics' (docs/recording.md): their names and columns,
// defined once for the recorder and for whatever else writes a recording (tests that build one).
#pragma once

#include <vector>

#include "beatsync/recorder/sqlite_store.hpp"

namespace beatsync::recorder {

// run: KEY, VALUE (epoch_ns, recorder, host, ...).
inline constexpr const char* kRunTable = "run";
std::vector<Column> RunColumns();
// events: the QoS events the recorder's readers saw (steady_ns, system_ns, topic, kind, side,
// total_count, count_change, alive_count, matched_count).
inline constexpr const char* kEventsTable = "events";
std::vector<Column> EventsColumns();
// topic_stats: per topic and writer, at the end (topic, source_id, received, first_seq,
// last_seq, lost).
inline constexpr const char* kTopicStatsTable = "topic_stats";
std::vector<Column> TopicStatsColumns();
// host_stalls: the host-stall probe's findings (due_system_ns, late_ms, cpu).
inline constexpr const char* kHostStallsTable = "host_stalls";
std::vector<Column> HostStallsColumns();

}  // namespace beatsync::recorder
