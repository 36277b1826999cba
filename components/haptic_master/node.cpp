// beatsync-haptic-master: the surgeon's side. Publishes surgeon/command (the commanded offset
// of the tool from the POI) at the control rate from one of three sources: a scripted surgeon
// (minimum-jerk moves; its own `script`, or a script file such as beatsync-live writes from a
// scenario), a recording's surgeon/command (replay), or a Linux
// input device (evdev). Reads haptic/feedback and reports the force the surgeon would feel.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <mutex>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/health.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/periodic.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/common/stats.hpp"
#include "beatsync/haptic_master/evdev.hpp"
#include "beatsync/haptic_master/surgeon_script.hpp"
#include "beatsync/idl/TeleopPubSubTypes.h"
#include "beatsync/idl/topics.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "beatsync/system/options.hpp"

namespace beatsync {
namespace {

enum class SurgeonSource { kScript, kReplay, kEvdev };

struct HapticMasterConfig {
  SurgeonSource source = SurgeonSource::kScript;  // script, replay, evdev
  double rate_hz = 0.0;          // surgeon/command rate; 0: the system's control rate
  double lead_s = 0.002;         // publish this long before each control tick
  std::string replay_path;       // source replay: a recording (SQLite) with a surgeon_command table
  haptic::EvdevConfig evdev;     // source evdev: the device and its mapping
  haptic::SurgeonScriptConfig script;  // source script: the moves
  std::string script_file;       // source script: a file of the script's shape replacing `script`

  static void Describe(config::Schema<HapticMasterConfig>& s) {
    s.Enum("source", &HapticMasterConfig::source, "where the offset comes from",
           {{"script", SurgeonSource::kScript}, {"replay", SurgeonSource::kReplay}, {"evdev", SurgeonSource::kEvdev}});
    s.Field("rate_hz", &HapticMasterConfig::rate_hz, "surgeon/command rate, Hz (0: the control rate)",
            config::InRange(0.0, 20000.0));
    s.Field("lead_s", &HapticMasterConfig::lead_s, "publish this long before each tick, s", config::InRange(0.0, 0.1));
    s.Field("replay_path", &HapticMasterConfig::replay_path, "recording to replay (source replay)");
    s.Group("evdev", &HapticMasterConfig::evdev, "input device (source evdev)");
    s.Group("script", &HapticMasterConfig::script, "scripted surgeon (source script)");
    s.Field("script_file", &HapticMasterConfig::script_file, "script file replacing `script` (source script)");
    s.Check("replay_path", [](const HapticMasterConfig& c) -> std::string {
      return c.source == SurgeonSource::kReplay && c.replay_path.empty() ? "is required for source replay" : "";
    });
    s.Check("evdev", [](const HapticMasterConfig& c) -> std::string {
      return c.source == SurgeonSource::kEvdev && c.evdev.device.empty() ? "device is required for source evdev" : "";
    });
  }
};

// A recorded surgeon: offsets by run time, from a recording's surgeon_command table.
class RecordedSurgeon {
 public:
  explicit RecordedSurgeon(const std::string& path) {
    recorder::SqliteReader db(path);
    if (!db.HasTable("surgeon_command")) throw InputError(path + ": no surgeon_command table to replay");
    std::int64_t epoch = 0;
    if (db.HasTable("run"))
      db.Query("SELECT value FROM run WHERE key = 'epoch_ns'", [&](const std::vector<recorder::Value>& r) {
        epoch = std::stoll(std::get<std::string>(r[0]));
      });
    db.Query("SELECT stamp_acquired_ns, offset_m, engaged FROM surgeon_command ORDER BY stamp_acquired_ns",
             [&](const std::vector<recorder::Value>& r) {
               if (epoch == 0) epoch = std::get<std::int64_t>(r[0]);
               t_.push_back(NsToSeconds(std::get<std::int64_t>(r[0]) - epoch));
               offset_mm_.push_back(1e3 * std::get<double>(r[1]));
               engaged_.push_back(std::get<std::int64_t>(r[2]) != 0);
             });
    if (t_.empty()) throw InputError(path + ": surgeon_command is empty");
    spdlog::info("replaying {} surgeon commands, {:.1f} s, from {}", t_.size(), t_.back() - t_.front(), path);
  }
  double OffsetMm(double t) const { return offset_mm_[Index(t)]; }
  bool Engaged(double t) const { return engaged_[Index(t)]; }

 private:
  std::size_t Index(double t) const {
    const auto it = std::upper_bound(t_.begin(), t_.end(), t);
    return it == t_.begin() ? 0 : static_cast<std::size_t>(it - t_.begin()) - 1;
  }
  std::vector<double> t_, offset_mm_;
  std::vector<bool> engaged_;
};

int Run(const NodeOptions& node, const HapticMasterConfig& cfg, const std::optional<system::SystemConfig>& sys) {
  const double rate = cfg.rate_hz > 0 ? cfg.rate_hz : (sys ? sys->loop.control_rate_hz : 0.0);
  if (rate <= 0) throw InputError("no rate: give --system or --set rate_hz=...");
  const double dt = 1.0 / rate;
  const double lead = std::min(cfg.lead_s, 0.4 * dt);

  std::optional<haptic::SurgeonScript> script;
  std::optional<RecordedSurgeon> recorded;
  std::optional<haptic::EvdevDecoder> device;
  int fd = -1;
  switch (cfg.source) {
    case SurgeonSource::kScript: {
      script.emplace(cfg.script_file.empty() ? cfg.script : config::LoadFile<haptic::SurgeonScriptConfig>(cfg.script_file));
      break;
    }
    case SurgeonSource::kReplay:
      recorded.emplace(cfg.replay_path);
      break;
    case SurgeonSource::kEvdev:
      fd = ::open(cfg.evdev.device.c_str(), O_RDONLY | O_NONBLOCK);
      if (fd < 0) throw InputError("evdev.device '" + cfg.evdev.device + "': " + std::strerror(errno));
      device.emplace(cfg.evdev);
      break;
  }

  RealClock clock;
  RunClock run(clock);
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  dds::HealthPublisher health(*participant, node.name);
  dds::Writer<idl::SurgeonCommandPubSubType> writer(*participant, topics::kSurgeonCommand, clock, {node.name, "", {}});
  std::mutex mutex;
  std::vector<double> force;
  dds::ReaderOptions<idl::HapticFeedbackPubSubType> fb_options;
  fb_options.on_sample = [&](const idl::HapticFeedback& f, const dds::ReceiveInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    force.push_back(std::fabs(f.force_n()));
  };
  dds::Reader<idl::HapticFeedbackPubSubType> fb_reader(*participant, topics::kHapticFeedback, fb_options);
  health.Set(dds::NodeStatus::kOk, "publishing");

  TickSchedule ticks(dt, 1, lead);
  ticks.Start(run.NowS());
  idl::SurgeonCommand cmd;
  double last_offset = std::nan("");
  while (!Shutdown::Requested()) {
    const double t = ticks.t_s();
    run.SleepUntil(ticks.wake_s());
    if (Shutdown::Requested()) break;
    double offset = 0, velocity = 0;
    bool engaged = true;
    if (script) {
      offset = script->OffsetMm(t);
      velocity = script->VelocityMmS(t);
    } else if (recorded) {
      offset = recorded->OffsetMm(t);
      engaged = recorded->Engaged(t);
      velocity = std::isnan(last_offset) ? 0.0 : (offset - last_offset) / dt;
    } else {
      input_event e{};
      while (true) {
        const ssize_t n = ::read(fd, &e, sizeof e);
        if (n == static_cast<ssize_t>(sizeof e)) {
          device->Feed(e);
          continue;
        }
        if (n < 0 && errno != EAGAIN && errno != EINTR)
          throw InputError("evdev.device '" + cfg.evdev.device + "': " + std::strerror(errno));
        break;
      }
      offset = device->offset_mm();
      engaged = device->engaged();
      velocity = std::isnan(last_offset) ? 0.0 : (offset - last_offset) / dt;
    }
    last_offset = offset;
    cmd.header().stamp_acquired_ns(run.ToSystemNs(t));
    cmd.offset_m(1e-3 * offset);
    cmd.offset_velocity_m_s(1e-3 * velocity);
    cmd.engaged(engaged);
    writer.Write(cmd);
    ticks.Next(run.NowS());
  }
  if (fd >= 0) ::close(fd);
  std::lock_guard<std::mutex> lock(mutex);
  const Summary f = Summarize(force);
  spdlog::info("{} commands; haptic feedback {} samples, |force| p50 {:.3f} N max {:.3f} N", writer.next_seq(),
               force.size(), f.p50, f.max);
  return 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-haptic-master: the surgeon's offset onto surgeon/command"};
  NodeOptions node;
  system::SystemOptions system_options;
  AddNodeOptions(app, node, "haptic-master");
  system_options.Add(app, false);
  return RunProgram("beatsync-haptic-master", app, [&] {
    app.parse(argc, argv);
    StartNode(node);
    const auto node_config = LoadNodeConfig<HapticMasterConfig>(node);
    if (PrintConfigIfAsked(node, node_config)) return 0;
    return Run(node, node_config, system_options.LoadIfGiven(node.config_dir));
  });
}
