// beatsync-simulator: the simulated world on real time. Publishes what a beating heart under
// an ultrasound scanner and an ECG monitor would give the system, from the same cores the bench
// uses: us/frame (B-mode frames at the scanner's rate, rendered with the POI and the tool tip at
// the frame's acquisition time, released after the scenario's acquisition delay), ecg/samples
// (blocks of the synthesised ECG) and sim/truth (the true POI motion, for evaluation only).
// Time 0 is the run's epoch; the tool is drawn where robot/state says it is.
#include <opencv2/core/utility.hpp>
#include <algorithm>
#include <cmath>
#include <deque>
#include <semaphore>
#include <memory>
#include <mutex>
#include <thread>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/health.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/pi_mutex.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/idl/EcgPubSubTypes.h"
#include "beatsync/idl/ImagingPubSubTypes.h"
#include "beatsync/idl/RobotPubSubTypes.h"
#include "beatsync/idl/SimPubSubTypes.h"
#include "beatsync/idl/convert.hpp"
#include "beatsync/imaging/us_frame_image.hpp"
#include "beatsync/idl/topics.hpp"
#include "beatsync/simulator/ecg.hpp"
#include "beatsync/simulator/heart.hpp"
#include "beatsync/simulator/schedule.hpp"
#include "frame_renderer.hpp"
#include "messages.hpp"
#include "beatsync/simulator/scenario_options.hpp"
#include "beatsync/common/fault_injection.hpp"
#include "beatsync/system/system.hpp"
#include "beatsync/simulator/sensor.hpp"
#include "beatsync/simulator/ultrasound.hpp"

namespace beatsync {
namespace {

enum class PoiSource { kImage, kDirect };

struct SimulatorConfig {
  double truth_rate_hz = 0.0;     // sim/truth rate; 0: the control rate of the scenario's system
  // image: B-mode frames on us/frame (the imaging node finds the POI); direct: the sensor
  // model's measurement straight onto us/poi (sonomicrometry, paper 002), no frames.
  PoiSource poi_source = PoiSource::kImage;
  bool publish_ecg = true;        // publish ecg/samples
  int ecg_lead = 0;               // lead number written into ecg/samples
  int render_priority = 2;        // real-time (SCHED_RR) priority of the frame renderer when real-time (0: normal scheduling)

  static void Describe(config::Schema<SimulatorConfig>& s) {
    s.Field("truth_rate_hz", &SimulatorConfig::truth_rate_hz, "sim/truth rate, Hz (0: the control rate)",
            config::InRange(0.0, 20000.0));
    s.Enum("poi_source", &SimulatorConfig::poi_source, "image (us/frame) or direct (us/poi from the sensor model)",
           {{"image", PoiSource::kImage}, {"direct", PoiSource::kDirect}});
    s.Field("publish_ecg", &SimulatorConfig::publish_ecg, "publish ecg/samples");
    s.Field("ecg_lead", &SimulatorConfig::ecg_lead, "lead number in ecg/samples", config::IntInRange(0, 15));
    s.Field("render_priority", &SimulatorConfig::render_priority,
            "Real-time (SCHED_RR) priority of the frame renderer when the simulator runs real-time: below every node's loop, "
            "above a starting node's (beatsync/common/realtime_start.hpp), which at normal scheduling delayed frames "
            "by 250 ms (0: normal scheduling)",
            config::IntInRange(0, 99));
  }
};

// The tool position as robot/state last reported it, extrapolated with its velocity.
class ToolPosition {
 public:
  explicit ToolPosition(double initial_mm) : mm_(initial_mm) {}
  void Update(double t_s, double position_m, double velocity_m_s) {
    std::lock_guard<std::mutex> lock(mutex_);
    t_ = t_s;
    mm_ = position_m * 1e3;
    v_ = velocity_m_s * 1e3;
    known_ = true;
  }
  double At(double t_s) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!known_) return mm_;
    return mm_ + v_ * std::clamp(t_s - t_, 0.0, 0.05);
  }

 private:
  mutable std::mutex mutex_;
  double t_ = 0, mm_, v_ = 0;
  bool known_ = false;
};

int Run(const NodeOptions& node, const SimulatorConfig& cfg, const sim::Scenario& sc) {
  RealClock clock;
  RunClock run(clock);
  if (!run.from_environment()) spdlog::warn("BEATSYNC_RUN_EPOCH_NS not set: scenario time 0 is this node's start");
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  dds::HealthPublisher health(*participant, node.name);
  dds::Writer<idl::SimTruthPubSubType> truth_writer(*participant, topics::kSimTruth, clock, {node.name, "", {}});
  const bool frames_on = cfg.poi_source == PoiSource::kImage;
  std::unique_ptr<dds::Writer<idl::UsFramePubSubType>> frame_writer;
  std::unique_ptr<dds::Writer<idl::PoiMeasurementPubSubType>> poi_writer;
  std::unique_ptr<dds::Writer<idl::EcgSamplesPubSubType>> ecg_writer;
  if (!frames_on) poi_writer = std::make_unique<dds::Writer<idl::PoiMeasurementPubSubType>>(*participant, topics::kUsPoi, clock, dds::WriterOptions{node.name, "", {}});
  if (frames_on) frame_writer = std::make_unique<dds::Writer<idl::UsFramePubSubType>>(*participant, topics::kUsFrame, clock, dds::WriterOptions{node.name, "", {}});
  if (cfg.publish_ecg) ecg_writer = std::make_unique<dds::Writer<idl::EcgSamplesPubSubType>>(*participant, topics::kEcgSamples, clock, dds::WriterOptions{node.name, "", {}});

  if (const FaultPlan* faults = NodeFaults(); faults && !frames_on)
    for (const auto& f : faults->faults)
      if (f.fault == FaultKind::kFreezeFrames || f.fault == FaultKind::kCorruptFrames)
        throw InputError("--faults " + node.faults_file + ": " + f.Describe() + " needs frames (poi_source image; it is direct)");
  sim::HeartSimulator heart(sc);
  sim::EcgSynthesizer ecg(sc, heart);
  sim::SensorModel scanner(sc.sensor, sc.seed);
  std::unique_ptr<FrameRenderer> renderer;
  if (frames_on) renderer = std::make_unique<FrameRenderer>(sc, run, cfg.render_priority);
  std::deque<sim::SensorSample> direct;  // direct measurements waiting for their availability
  // The scanner's view: a robot-frame position s appears at s + offset along the image's axis.
  const double image_offset_mm = sim::ScannerCalibrationOf(sc).axis_offset_mm;
  ToolPosition tool(sim::ToolStartMm(heart, sc));
  dds::ReaderOptions<idl::RobotStatePubSubType> robot_options;
  robot_options.on_sample = [&](const idl::RobotState& s, const dds::ReceiveInfo&) {
    // The robot's stamp on this node's clock (the robot cart's clock may disagree).
    tool.Update(run.ToSeconds(health.clocks().ToLocalNs(s.header().source_id(), s.header().stamp_acquired_ns())), s.position_m(),
                s.velocity_m_s());
  };
  dds::Reader<idl::RobotStatePubSubType> robot_reader(*participant, topics::kRobotState, robot_options);

  const double truth_dt =
      1.0 / (cfg.truth_rate_hz > 0 ? cfg.truth_rate_hz : system::LoadSystem(sc.system, node.config_dir).loop.control_rate_hz);
  const std::size_t block = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(sc.ecg.block_s * ecg.sample_rate_hz())));
  const double end_s = sc.duration_s;
  spdlog::info("scenario {} seed {}: heart {} bpm, frames {} Hz released after {:.1f} ms, ECG {} Hz in blocks of {}, "
               "truth at {:.0f} Hz, until t = {:.0f} s", sc.name, sc.seed, sc.heart.rate_bpm, sc.sensor.rate_hz,
               sc.sensor.delay_s * 1e3, ecg.sample_rate_hz(), block, 1.0 / truth_dt, end_s);

  long truth_k = 0;
  std::uint64_t frames = 0, dropped = 0, late = 0;
  std::vector<std::uint8_t> last_good;  // the last frame released unfaulted (a drill's freeze repeats it)
  bool frame_retry = false;  // the due frame was not rendered yet
  double frame_retry_s = 0;  // when to look again
  health.Set(dds::NodeStatus::kOk, "waiting for the run epoch");
  // Started after the run's epoch (restarted mid-run): the world has gone on. Join it now
  // rather than replay it from t = 0 as fast as the host allows (stale samples for seconds).
  if (const double joined = run.NowS(); joined > 0) {
    truth_k = static_cast<long>(std::ceil(joined / truth_dt));
    if (cfg.publish_ecg)
      while (ecg.SampleTime(ecg.next_index()) < joined) ecg.Next(block);
    while (scanner.AcquisitionTime(scanner.next_frame()) < joined) scanner.MeasureNext(0.0);
    spdlog::warn("started {:.3f} s after the run's epoch: the world joins there", joined);
  }
  while (!Shutdown::Requested()) {
    sim::SimEventTimes times;
    times.truth = static_cast<double>(truth_k) * truth_dt;
    if (cfg.publish_ecg) times.ecg_block = ecg.SampleTime(ecg.next_index() + block);  // the block's end
    times.acquisition = scanner.AcquisitionTime(scanner.next_frame());
    times.release = renderer ? renderer->NextRelease() : (direct.empty() ? sim::SimEventTimes::kNever : direct.front().t_available_s);
    if (frame_retry) times.release = std::max(times.release, frame_retry_s);  // a due frame still rendering
    const auto [event, next] = sim::NextEvent(times, end_s);
    if (event == sim::SimEvent::kEnd) {
      spdlog::info("scenario ended at t = {:.1f} s", end_s);
      break;
    }
    run.SleepUntil(next);
    if (Shutdown::Requested()) break;
    if (truth_k == 0) health.Set(dds::NodeStatus::kOk, "running");

    const double t_acq = times.acquisition;
    if (event == sim::SimEvent::kTruth) {
      idl::SimTruth s = ToSimTruth(heart.At(next), next, run);
      truth_writer.Write(s);
      ++truth_k;
    } else if (event == sim::SimEvent::kEcgBlock) {
      const std::uint64_t first = ecg.next_index();
      idl::EcgSamples s;
      s.header().stamp_acquired_ns(run.ToSystemNs(ecg.SampleTime(first)));
      s.sample_rate_hz(ecg.sample_rate_hz());
      s.first_sample_index(first);
      s.lead(static_cast<std::uint16_t>(cfg.ecg_lead));
      s.samples_mv(ecg.Next(block));
      ecg_writer->Write(s);
    } else if (event == sim::SimEvent::kAcquisition && !frames_on) {
      sim::SensorSample m = scanner.MeasureNext(heart.PoiMm(t_acq));
      if (!direct.empty()) m.t_available_s = std::max(m.t_available_s, direct.back().t_available_s);
      direct.push_back(m);
    } else if (event == sim::SimEvent::kRelease && !frames_on) {
      const sim::SensorSample m = direct.front();
      direct.pop_front();
      idl::PoiMeasurement p = ToPoiMeasurement(m, tool.At(m.t_acquired_s), run);
      poi_writer->Write(p);
      ++frames;
    } else if (event == sim::SimEvent::kAcquisition) {
      // The frame shows the heart and the tool at its acquisition time; the scanner delivers
      // it after its acquisition and processing delay (or drops it).
      const sim::SensorSample timing = scanner.MeasureNext(0.0);
      if (!timing.valid) {
        ++dropped;
        continue;
      }
      renderer->Submit(t_acq, timing.t_available_s, tool.At(t_acq) + image_offset_mm, heart.PoiMm(t_acq) + image_offset_mm);
    } else {
      bool waiting = false;
      if (auto job = renderer->TakeDue(run.NowS(), &waiting)) {
        if (const FaultPlan* faults = NodeFaults()) {  // a drill's frozen or corrupted frames
          if (const FaultStep* fault = faults->FrameFault(job->t_acq_s))
            ApplyFrameFault(*fault, last_good, frame_writer->next_seq(), &job->frame.pixels());
          else
            last_good = job->frame.pixels();
        }
        frame_writer->Write(job->frame);
        ++frames;
        frame_retry = false;
      } else if (waiting) {
        // Not rendered yet at its release time: publish it as soon as it is (and count it
        // late), looking again every 0.5 ms without holding up the truth and the ECG.
        if (!frame_retry) ++late;
        frame_retry = true;
        frame_retry_s = run.NowS() + 0.0005;
      }
    }
  }
  spdlog::info("published {} truth samples, {} frames ({} dropped by the scanner model, {} rendered after their release time), {} ECG blocks",
               truth_writer.next_seq(), frames, dropped, late, ecg_writer ? ecg_writer->next_seq() : 0);
  return 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-simulator: the simulated heart, scanner and ECG on real time"};
  NodeOptions node;
  sim::ScenarioOptions scenario;
  AddNodeOptions(app, node, "simulator");
  scenario.Add(app, true);
  return RunProgram("beatsync-simulator", app, [&] {
    app.parse(argc, argv);
    StartNode(node);
    // OpenCV's worker pool spins while it waits for work: under real-time scheduling on a small host the
    // spinning workers starve the threads they wait for (the first tracked frame took 350 ms).
    // One thread: a frame is a few ms of work, done in sequence.
    cv::setNumThreads(0);
    const auto cfg = LoadNodeConfig<SimulatorConfig>(node);
    if (PrintConfigIfAsked(node, cfg)) return 0;
    sim::Scenario sc = scenario.Load(node.config_dir);
    if (const FaultStep* episode = NodeFaults() ? NodeFaults()->Arrhythmia() : nullptr) {
      // A drill's arrhythmia: the record's beats spliced into the heart's own rhythm.
      sc.arrhythmia.record = episode->record;
      sc.arrhythmia.record_from_s = episode->record_from_s;
      sc.arrhythmia.record_at_s = episode->at_s;
      sc.arrhythmia.record_for_s = episode->duration_s;
      sim::LoadRecordedBeats("", &sc);
    }
    return Run(node, cfg, sc);
  });
}
