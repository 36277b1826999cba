// beatsync-imaging: us/frame (or a video file, or a V4L2 capture device) -> the POI tracker
// (paper 000 sec. IV-A) -> us/poi: the POI in the robot frame (registered, Approach 1), the
// tool tip, and the tool-POI distance (Approach 2), stamped with the frame's acquisition time.
#include <opencv2/core/utility.hpp>
#include <cmath>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/health.hpp"
#include "beatsync/common/fault_injection.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/stats.hpp"
#include "beatsync/idl/ImagingPubSubTypes.h"
#include "beatsync/idl/topics.hpp"
#include "beatsync/imaging/frame_source.hpp"
#include "beatsync/imaging/tracker.hpp"
#include "beatsync/imaging/us_frame_image.hpp"

namespace beatsync {
namespace {

enum class SourceKind { kTopic, kFile, kV4l2 };

struct ImagingConfig {
  SourceKind source = SourceKind::kTopic;  // where frames come from
  std::string source_path;                 // file path or /dev/videoN for file and v4l2
  double source_latency_s = 0.0;           // acquisition-to-capture latency of a file or device source
  double axis_offset_mm = 0.0;             // robot-frame position = registered axis position - this
  std::string calibration_file;            // a scanner calibration (registration + axis offset) replacing both
  imaging::TrackerConfig tracker;          // the tracker and its registration

  static void Describe(config::Schema<ImagingConfig>& s) {
    s.Enum("source", &ImagingConfig::source, "frame source",
           {{"topic", SourceKind::kTopic}, {"file", SourceKind::kFile}, {"v4l2", SourceKind::kV4l2}});
    s.Field("source_path", &ImagingConfig::source_path, "file path or /dev/videoN");
    s.Field("source_latency_s", &ImagingConfig::source_latency_s, "acquisition-to-capture latency, s",
            config::InRange(0.0, 2.0));
    s.Field("axis_offset_mm", &ImagingConfig::axis_offset_mm, "robot frame = registered axis position - this, mm",
            config::InRange(-1e4, 1e4));
    s.Field("calibration_file", &ImagingConfig::calibration_file,
            "scanner calibration file (registration, axis_offset_mm) replacing tracker.registration and axis_offset_mm");
    s.Group("tracker", &ImagingConfig::tracker, "POI tracker (paper 000 sec. IV-A)");
    s.Check("source_path", [](const ImagingConfig& c) -> std::string {
      if (c.source != SourceKind::kTopic && c.source_path.empty()) return "is required for source file and v4l2";
      return {};
    });
  }
};

class ImagingNode {
 public:
  ImagingNode(const NodeOptions& node, const ImagingConfig& cfg)
      : cfg_(cfg),
        name_(node.name),
        tracker_(cfg.tracker),
        participant_(dds::Participant::Create(dds::ParticipantOptionsFor(node))),
        health_(*participant_, node.name),
        poi_writer_(*participant_, topics::kUsPoi, clock_, {node.name, "", {}}) {}

  // A frame from us/frame or from the node's own source: tracked, or (bad layout, a corrupted
  // frame) published as invalid with what is wrong, so that the loop sees the frame failed
  // rather than a gap.
  void ProcessFrame(const idl::UsFrame& f) {
    // The frame's stamp on this node's clock (a scanner bridge on another host may disagree).
    const std::int64_t acquired_ns = health_.clocks().ToLocalNs(f.header().source_id(), f.header().stamp_acquired_ns());
    if (const std::string bad = imaging::CheckUsFrame(f); !bad.empty()) {
      imaging::TrackResult r;
      r.reason = "corrupt frame: " + bad;
      tracker_.Reset();
      Publish(r, acquired_ns, f.header().seq(), std::nan(""));
      return;
    }
    const auto t0 = clock_.SteadyNowNs();
    const imaging::TrackResult r = tracker_.Process(imaging::ImageOf(f));
    Publish(r, acquired_ns, f.header().seq(), NsToSeconds(clock_.SteadyNowNs() - t0) * 1e3);
  }

  void Publish(const imaging::TrackResult& r, std::int64_t acquired_ns, std::uint64_t frame_seq, double process_ms) {
    if (std::isfinite(process_ms)) process_ms_.push_back(process_ms);
    idl::PoiMeasurement m;
    m.header().stamp_acquired_ns(acquired_ns);
    m.frame_seq(frame_seq);
    m.valid(r.valid);
    m.confidence(r.confidence);
    m.reason(r.reason);
    m.contact(r.contact);
    m.poi_position_m(1e-3 * (r.poi_mm - cfg_.axis_offset_mm));
    m.tool_tip_position_m(1e-3 * (r.tip_mm - cfg_.axis_offset_mm));
    m.tool_poi_distance_m(1e-3 * (r.tip_mm - r.poi_mm));  // tool - POI, the tracking-error convention
    m.poi_px_x(r.poi_px.x);
    m.poi_px_y(r.poi_px.y);
    m.tip_px_x(r.tip_px.x);
    m.tip_px_y(r.tip_px.y);
    poi_writer_.Write(m);
    ++frames_;
    invalid_ += r.valid ? 0 : 1;
    if (!r.valid && LogNthOccurrence(invalid_)) spdlog::warn("frame {}: no POI ({})", frame_seq, r.reason);
    health_.Set(r.valid ? dds::NodeStatus::kOk : dds::NodeStatus::kDegraded, r.valid ? "tracking" : r.reason);
  }

  int RunOnTopic() {
    dds::ReaderOptions<idl::UsFramePubSubType> options;
    options.on_sample = [&](const idl::UsFrame& f, const dds::ReceiveInfo&) { ProcessFrame(f); };
    dds::Reader<idl::UsFramePubSubType> reader(*participant_, topics::kUsFrame, options);
    while (!Shutdown::Requested()) Shutdown::WaitFor(std::chrono::milliseconds(100));
    return 0;
  }

  int RunOnSource(imaging::FrameSource& source) {
    spdlog::info("frames from {}", source.Describe());
    // The frames go onto us/frame too, so the recording holds what the tracker saw.
    dds::Writer<idl::UsFramePubSubType> frame_writer(*participant_, topics::kUsFrame, clock_, {name_, "", {}});
    const RunClock run(clock_);
    std::vector<std::uint8_t> last_good;  // a drill's frozen frames repeat it
    while (!Shutdown::Requested()) {
      auto f = source.Next(clock_.SystemNowNs());
      if (!f) {
        spdlog::info("end of {}", source.Describe());
        break;
      }
      const cv::Mat grey = imaging::ToGrey(f->image);
      idl::UsFrame out;
      out.header().stamp_acquired_ns(f->acquired_ns);
      imaging::ToUsFrame(grey, cfg_.tracker.registration.mm_per_px, &out);
      if (const FaultPlan* faults = NodeFaults()) {
        if (const FaultStep* fault = faults->FrameFault(run.ToSeconds(f->acquired_ns)))
          ApplyFrameFault(*fault, last_good, frame_writer.next_seq(), &out.pixels());
        else
          last_good = out.pixels();
      }
      frame_writer.Write(out);
      ProcessFrame(out);
    }
    return 0;
  }

  void PrintSummary() const {
    const Summary s = Summarize(process_ms_);
    spdlog::info("{} frames, {} without a POI; tracker {:.2f} ms median, {:.2f} ms p99", frames_, invalid_, s.p50, s.p99);
  }

 private:
  ImagingConfig cfg_;
  std::string name_;
  RealClock clock_;
  imaging::PoiTracker tracker_;
  std::unique_ptr<dds::Participant> participant_;
  dds::HealthPublisher health_;
  dds::Writer<idl::PoiMeasurementPubSubType> poi_writer_;
  std::vector<double> process_ms_;
  std::uint64_t frames_ = 0, invalid_ = 0;
};

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-imaging: B-mode frames -> POI tracker -> us/poi"};
  NodeOptions node;
  AddNodeOptions(app, node, "imaging");
  return RunProgram("beatsync-imaging", app, [&] {
    app.parse(argc, argv);
    StartNode(node);
    // OpenCV's worker pool spins while it waits for work: under real-time scheduling on a small host the
    // spinning workers starve the threads they wait for (the first tracked frame took 350 ms).
    // One thread: a frame is a few ms of work, done in sequence.
    cv::setNumThreads(0);
    auto cfg = LoadNodeConfig<ImagingConfig>(node);
    if (PrintConfigIfAsked(node, cfg)) return 0;
    if (!cfg.calibration_file.empty()) {
      const auto calibration = config::LoadFile<imaging::ScannerCalibration>(cfg.calibration_file);
      cfg.tracker.registration = calibration.registration;
      cfg.axis_offset_mm = calibration.axis_offset_mm;
    }
    ImagingNode imaging(node, cfg);
    int rc = 0;
    const auto latency = SecondsToNs(cfg.source_latency_s);
    if (cfg.source == SourceKind::kTopic) {
      if (const FaultPlan* faults = NodeFaults())
        for (const auto& f : faults->faults)
          if (f.fault == FaultKind::kFreezeFrames || f.fault == FaultKind::kCorruptFrames)
            throw InputError("--faults " + node.faults_file + ": " + f.Describe() +
                             " needs the frames made here (source file or v4l2); with source topic the simulator makes them");
      rc = imaging.RunOnTopic();
    } else {
      auto source = cfg.source == SourceKind::kFile ? imaging::OpenVideoFile(cfg.source_path, latency)
                                                    : imaging::OpenV4l2Device(cfg.source_path, 0, 0, latency);
      rc = imaging.RunOnSource(*source);
    }
    imaging.PrintSummary();
    return rc;
  });
}
