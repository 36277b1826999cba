#include "beatsync/sysid/record.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <variant>

#include "beatsync/idl/topics.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "beatsync/recorder/topics.hpp"

namespace beatsync::sysid {

namespace {
std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  return s.substr(i);
}
std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}
}  // namespace

Record LoadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RecordError(path + ": cannot open");
  Record r;
  r.source = path;
  std::string line;
  std::size_t line_no = 0;
  std::map<std::string, std::size_t> col;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    header = Split(line);
    break;
  }
  if (header.empty()) throw RecordError(path + ": empty file (expected the header time_s,current_A,position_m)");
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* need : {"time_s", "current_A", "position_m"})
    if (!col.count(need))
      throw RecordError(path + ":" + std::to_string(line_no) + ": missing column '" + need +
                        "' (the header must name time_s, current_A and position_m)");
  const std::size_t ct = col["time_s"], cu = col["current_A"], cy = col["position_m"];
  while (std::getline(in, line)) {
    ++line_no;
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    const auto cells = Split(line);
    auto get = [&](std::size_t c, const char* name) {
      if (c >= cells.size())
        throw RecordError(path + ":" + std::to_string(line_no) + ": column '" + name + "' is missing in this row");
      const std::string& s = cells[c];
      double v = 0;
      auto res = std::from_chars(s.data(), s.data() + s.size(), v);
      if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size())
        throw RecordError(path + ":" + std::to_string(line_no) + ": column '" + name + "': '" + s + "' is not a number");
      if (!std::isfinite(v))
        throw RecordError(path + ":" + std::to_string(line_no) + ": column '" + name + "': not finite (" + s + ")");
      return v;
    };
    r.t_s.push_back(get(ct, "time_s"));
    r.current_a.push_back(get(cu, "current_A"));
    r.position_m.push_back(get(cy, "position_m"));
  }
  return r;
}

Record LoadRecording(const std::string& path) {
  Record r;
  r.source = path;
  try {
    const recorder::SqliteReader db(path);
    const std::string table = recorder::TableName(topics::kRobotState.name);
    if (!db.HasTable(table)) throw RecordError(path + ": no " + table + " table (a recording of " + topics::kRobotState.name + ")");
    std::int64_t t0 = 0;
    db.Query("SELECT stamp_acquired_ns, current_a, position_m FROM " + table + " ORDER BY stamp_acquired_ns",
             [&](const std::vector<recorder::Value>& row) {
               const auto ns = std::get<std::int64_t>(row.at(0));
               if (r.t_s.empty()) t0 = ns;
               r.t_s.push_back(static_cast<double>(ns - t0) * 1e-9);
               r.current_a.push_back(std::get<double>(row.at(1)));
               r.position_m.push_back(std::get<double>(row.at(2)));
             });
  } catch (const RecordError&) {
    throw;
  } catch (const std::bad_variant_access&) {
    throw RecordError(path + ": robot_state's stamp_acquired_ns, current_a, position_m are not integer, real, real");
  } catch (const InputError& e) {
    throw RecordError(e.what());
  }
  // robot/state's current_a is the mean over the period that ended at its state; a Record's
  // current at k is what was applied over [t_k, t_k+1): the next state's.
  // (The last state's own input is never used: nothing follows it.)
  if (r.current_a.size() >= 2) {
    r.current_a.erase(r.current_a.begin());
    r.current_a.push_back(r.current_a.back());
  }
  return r;
}

Record LoadRecord(const std::string& path) {
  auto ends = [&](const std::string& e) { return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0; };
  if (ends(".csv")) return LoadCsv(path);
  if (ends(".db") || ends(".sqlite") || ends(".sqlite3")) return LoadRecording(path);
  throw RecordError(path + ": unknown input type (expected .csv, or a recording .db/.sqlite)");
}

void Validate(const Record& r, const RecordChecks& c) {
  const std::string& f = r.source;
  if (r.size() < c.min_samples)
    throw RecordError(f + ": too short: " + std::to_string(r.size()) + " samples, at least " +
                      std::to_string(c.min_samples) + " needed");
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!std::isfinite(r.t_s[i]) || !std::isfinite(r.current_a[i]) || !std::isfinite(r.position_m[i]))
      throw RecordError(f + ": sample " + std::to_string(i) + " is not finite");
    if (i > 0 && r.t_s[i] <= r.t_s[i - 1])
      throw RecordError(f + ": time is not increasing at sample " + std::to_string(i) + " (" +
                        std::to_string(r.t_s[i - 1]) + " then " + std::to_string(r.t_s[i]) + " s)");
  }
  if (r.t_s.back() - r.t_s.front() < c.min_duration_s)
    throw RecordError(f + ": too short: " + std::to_string(r.t_s.back() - r.t_s.front()) + " s, at least " +
                      std::to_string(c.min_duration_s) + " s needed");
  double mean = 0, sq = 0;
  for (double u : r.current_a) mean += u;
  mean /= static_cast<double>(r.size());
  for (double u : r.current_a) sq += (u - mean) * (u - mean);
  const double sd = std::sqrt(sq / static_cast<double>(r.size()));
  if (sd < c.min_input_sd_a)
    throw RecordError(f + ": the current hardly varies (sd " + std::to_string(sd) +
                      " A): no excitation, J and B cannot be identified");
  double ymean = 0, ysq = 0;
  for (double y : r.position_m) ymean += y;
  ymean /= static_cast<double>(r.size());
  for (double y : r.position_m) ysq += (y - ymean) * (y - ymean);
  const double ysd = std::sqrt(ysq / static_cast<double>(r.size()));
  if (ysd < c.min_position_sd_m)
    throw RecordError(f + ": the position hardly moves (sd " + std::to_string(ysd) +
                      " m): the excitation does not reach the mechanics, J and B cannot be identified");
}

Record Slice(const Record& r, std::size_t begin, std::size_t end) {
  Record s;
  s.source = r.source;
  s.t_s.assign(r.t_s.begin() + static_cast<std::ptrdiff_t>(begin), r.t_s.begin() + static_cast<std::ptrdiff_t>(end));
  s.current_a.assign(r.current_a.begin() + static_cast<std::ptrdiff_t>(begin), r.current_a.begin() + static_cast<std::ptrdiff_t>(end));
  s.position_m.assign(r.position_m.begin() + static_cast<std::ptrdiff_t>(begin), r.position_m.begin() + static_cast<std::ptrdiff_t>(end));
  return s;
}

void WriteCsv(const Record& r, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw RecordError(path + ": cannot write");
  out.precision(12);
  out << "time_s,current_A,position_m\n";
  for (std::size_t i = 0; i < r.size(); ++i) out << r.t_s[i] << ',' << r.current_a[i] << ',' << r.position_m[i] << '\n';
}

}  // namespace beatsync::sysid
