#include "beatsync/recorder/recorder_tables.hpp"

namespace beatsync::recorder {

std::vector<Column> RunColumns() { return {{"key", ColumnType::kText}, {"value", ColumnType::kText}}; }

std::vector<Column> EventsColumns() {
  return {{"steady_ns", ColumnType::kInteger},   {"system_ns", ColumnType::kInteger},   {"topic", ColumnType::kText},
          {"kind", ColumnType::kText},           {"side", ColumnType::kText},           {"total_count", ColumnType::kInteger},
          {"count_change", ColumnType::kInteger}, {"alive_count", ColumnType::kInteger}, {"matched_count", ColumnType::kInteger}};
}

std::vector<Column> TopicStatsColumns() {
  return {{"topic", ColumnType::kText},         {"source_id", ColumnType::kText}, {"received", ColumnType::kInteger},
          {"first_seq", ColumnType::kInteger},  {"last_seq", ColumnType::kInteger}, {"lost", ColumnType::kInteger}};
}

std::vector<Column> HostStallsColumns() {
  return {{"due_system_ns", ColumnType::kInteger}, {"late_ms", ColumnType::kReal}, {"cpu", ColumnType::kInteger}};
}

}  // namespace beatsync::recorder
