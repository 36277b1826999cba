#include "beatsync/launcher/thread_report.hpp"

#include <dirent.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "beatsync/common/process.hpp"

namespace beatsync::launch {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* PolicyName(int policy) {
  switch (policy) {
    case 0: return "OTHER";
    case 1: return "FIFO";
    case 2: return "RR";
    case 3: return "BATCH";
    case 5: return "IDLE";
    case 6: return "DEADLINE";
  }
  return "?";
}

// gdb's stacks of every thread of `pid`, or why there are none.
std::string UserStacks(int pid) {
  const std::string gdb = FindExecutable("gdb");
  if (gdb.empty()) return "  (no user stacks: gdb is not installed)\n";
  SpawnOptions o;
  o.executable = gdb;
  o.args = {"-p", std::to_string(pid), "-batch", "-nx", "-ex", "set pagination off", "-ex", "thread apply all bt 25"};
  std::unique_ptr<ChildProcess> child;
  try {
    child = ChildProcess::Spawn(o);
  } catch (const std::exception& e) {
    return std::string("  (no user stacks: ") + e.what() + ")\n";
  }
  std::string out;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!child->OutputClosed() && std::chrono::steady_clock::now() < until)
    for (auto& [is_err, line] : child->ReadLines(std::chrono::milliseconds(100)))
      if (!is_err) out += "  " + line + "\n";
  if (!child->OutputClosed()) out += "  (gdb did not finish within 30 s; stopped)\n";
  child->Stop(std::chrono::milliseconds(500));
  return out;
}

}  // namespace

std::optional<ThreadSample> ParseTaskStat(const std::string& line) {
  // pid (comm) state ppid ...: comm may hold spaces and parentheses, so it ends at the last ')'.
  const auto open = line.find('(');
  const auto close = line.rfind(')');
  if (open == std::string::npos || close == std::string::npos || close < open || close + 2 >= line.size())
    return std::nullopt;
  ThreadSample s;
  char* end = nullptr;
  s.tid = static_cast<int>(std::strtol(line.c_str(), &end, 10));
  if (end == line.c_str() || s.tid <= 0) return std::nullopt;
  s.name = line.substr(open + 1, close - open - 1);
  std::istringstream rest(line.substr(close + 2));
  std::vector<std::string> f;  // f[0] is field 3 (state), f[k] field k + 3
  for (std::string w; rest >> w;) f.push_back(w);
  if (f.size() < 39) return std::nullopt;
  s.state = f[0].empty() ? '?' : f[0][0];
  s.cpu_ticks = std::atoll(f[11].c_str()) + std::atoll(f[12].c_str());  // fields 14 utime, 15 stime
  s.processor = std::atoi(f[36].c_str());                                 // field 39
  s.rt_priority = std::atoi(f[37].c_str());                               // field 40
  s.policy = std::atoi(f[38].c_str());                                    // field 41
  return s;
}

std::vector<ThreadSample> ReadThreads(int pid) {
  std::vector<ThreadSample> out;
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return out;
  while (const dirent* e = readdir(d)) {
    if (e->d_name[0] == '.') continue;
    if (auto s = ParseTaskStat(ReadAll(dir + "/" + e->d_name + "/stat"))) out.push_back(*s);
  }
  closedir(d);
  return out;
}

// While it lives, the calling thread (and what it starts: gdb) runs at SCHED_FIFO 99 where that
// is allowed: a report of threads that starve the host must not be starved by them.
class ReportPriority {
 public:
  ReportPriority() {
    policy_ = sched_getscheduler(0);
    sched_getparam(0, &previous_);
    sched_param p{};
    p.sched_priority = 99;
    raised_ = sched_setscheduler(0, SCHED_FIFO, &p) == 0;
  }
  ~ReportPriority() {
    if (raised_) sched_setscheduler(0, policy_, &previous_);
  }
  ReportPriority(const ReportPriority&) = delete;
  ReportPriority& operator=(const ReportPriority&) = delete;

 private:
  int policy_ = 0;
  sched_param previous_{};
  bool raised_ = false;
};

std::string DescribeThreads(const std::vector<WatchedProcess>& processes, std::chrono::milliseconds interval) {
  const ReportPriority priority;
  std::map<int, long long> before;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& p : processes)
    for (const auto& t : ReadThreads(p.pid)) before[t.tid] = t.cpu_ticks;
  std::this_thread::sleep_for(interval);
  struct Row {
    const WatchedProcess* process;
    ThreadSample thread;
    double cpu;  // share of one CPU over the interval
  };
  std::vector<Row> rows;
  const double ticks_per_s = static_cast<double>(sysconf(_SC_CLK_TCK));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& p : processes)
    for (const auto& t : ReadThreads(p.pid)) {
      const auto b = before.find(t.tid);
      const double ticks = b == before.end() ? 0.0 : static_cast<double>(t.cpu_ticks - b->second);
      rows.push_back({&p, t, seconds > 0 ? ticks / ticks_per_s / seconds : 0.0});
    }
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.cpu > b.cpu; });
  std::ostringstream out;
  out << "threads of " << processes.size() << " processes, CPU over " << static_cast<long>(1e3 * seconds)
      << " ms, busiest first:\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-20s %7s %7s %-16s %5s %-12s %4s %6s\n", "node", "pid", "tid", "thread", "state",
                "policy", "cpu", "cpu %");
  out << line;
  for (const auto& r : rows) {
    std::string policy = PolicyName(r.thread.policy);
    if (r.thread.rt_priority > 0) policy += ' ' + std::to_string(r.thread.rt_priority);
    std::snprintf(line, sizeof line, "  %-20s %7d %7d %-16s %5c %-12s %4d %6.1f\n", r.process->node.c_str(), r.process->pid,
                  r.thread.tid, r.thread.name.c_str(), r.thread.state, policy.c_str(), r.thread.processor, 100.0 * r.cpu);
    out << line;
  }
  // The stacks asked for, and those of every process with a thread that kept a CPU busy: it is
  // what the others wait for.
  std::map<int, double> busiest;  // pid -> its busiest thread's share
  for (const auto& r : rows) busiest[r.process->pid] = std::max(busiest[r.process->pid], r.cpu);
  for (const auto& p : processes) {
    const bool busy = busiest[p.pid] >= 0.5;
    if (!p.stacks && !busy) continue;
    out << "\nstacks of " << p.node << " (pid " << p.pid << ")";
    if (busy) out << ", a thread of it at " << static_cast<int>(100.0 * busiest[p.pid]) << " % of a CPU";
    out << ":\n";
    for (const auto& t : ReadThreads(p.pid)) {
      const std::string base = "/proc/" + std::to_string(p.pid) + "/task/" + std::to_string(t.tid);
      std::string wchan = ReadAll(base + "/wchan");
      out << " thread " << t.tid << " " << t.name << " (" << t.state << ", waits in " << (wchan.empty() ? "-" : wchan)
          << "), kernel stack:\n";
      std::istringstream ks(ReadAll(base + "/stack"));
      bool any = false;
      for (std::string l; std::getline(ks, l);) {
        out << "    " << l << "\n";
        any = true;
      }
      if (!any) out << "    (not readable)\n";
    }
    out << " user stacks:\n" << UserStacks(p.pid);
  }
  return out.str();
}

}  // namespace beatsync::launch
