// beatsync-drill over real DDS, the whole system live: the primary controller killed (the
// standby takes over within 3 control periods, no command step above the law's own, the
// primary takes the command back without one after its restart), and the motion predictor
// killed (the monitor retracts within the stream's line, the tool stays off the tissue, and the
// restarted system tracks again by itself), and the predictor frozen for 100 ms (ridden
// through) and 400 ms (retracted, then tracking again). Each report's verdict and criteria are
// checked.
#include <gtest/gtest.h>

#include <fstream>

#include "test_support.hpp"

namespace beatsync {
namespace {

using namespace std::chrono_literals;
using testing::NodeProcess;

struct DrillRun {
  int exit_code = -1;
  nlohmann::json report;
  std::string output;
};

DrillRun RunDrill(const std::string& script, const std::string& domain) {
  testing::CleanSharedMemory();
  const std::string keep = testing::WriteTempFile("keep-" + domain, "");
  const std::string out = keep.substr(0, keep.rfind('/')) + "/drill-" + domain;
  NodeProcess drill("beatsync-drill", {testing::SourceDir() + "/deploy/drills/" + script, "--output-dir", out, "--no-plots"},
                    {{"BEATSYNC_DOMAIN", domain}, {"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}});
  DrillRun r;
  auto st = drill.WaitExit(240s);
  r.output = drill.AllOutput();
  if (!st) return r;
  r.exit_code = st->exited ? st->code : -1;
  std::ifstream in(out + "/report.json");
  if (in.good()) r.report = nlohmann::json::parse(in);
  testing::CleanSharedMemory();
  return r;
}

// The criterion `name` of the step whose name starts with `step`.
nlohmann::json Criterion(const nlohmann::json& report, const std::string& step, const std::string& name) {
  for (const auto& c : report["criteria"])
    if (c["step"].get<std::string>().rfind(step, 0) == 0 && c["criterion"] == name) return c;
  return nullptr;
}

TEST(Drill, KillThePrimaryTheStandbyTakesOverAndTheCommandReturns) {
  const DrillRun r = RunDrill("kill-primary.yaml", "158");
  ASSERT_FALSE(r.report.is_null()) << r.output;
  EXPECT_EQ(r.report["verdict"], "PASS") << r.report.dump(2);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto takeover = Criterion(r.report, "kill controller-primary", "takeover");
  ASSERT_FALSE(takeover.is_null()) << r.report.dump(2);
  // The time itself is the criterion's (a miss inside a measured host stall is reported apart,
  // as the verdict does); the test checks it was judged against 3 control periods.
  EXPECT_TRUE(takeover["pass"].get<bool>() || takeover["in_host_stall"].get<bool>()) << takeover.dump();
  EXPECT_DOUBLE_EQ(takeover["limit"].get<double>(), 30.0) << "3 control periods of 10 ms";
  for (const char* c : {"command_jump", "takeover_error", "mode_kept", "tissue"})
    EXPECT_FALSE(Criterion(r.report, "kill controller-primary", c).is_null()) << c;
  // After its restart the primary takes the command back without a step.
  const auto back = Criterion(r.report, "restart controller-primary", "command_jump");
  ASSERT_FALSE(back.is_null()) << "the primary never took the command back\n" << r.report.dump(2);
  EXPECT_TRUE(back["pass"].get<bool>()) << back.dump();
  EXPECT_FALSE(Criterion(r.report, "run", "loss").is_null());
}

TEST(Drill, KillThePredictorTheMonitorRetractsAndTheSystemRecovers) {
  const DrillRun r = RunDrill("kill-predictor.yaml", "159");
  ASSERT_FALSE(r.report.is_null()) << r.output;
  EXPECT_EQ(r.report["verdict"], "PASS") << r.report.dump(2);
  const auto detection = Criterion(r.report, "kill motion-predictor", "detection");
  ASSERT_FALSE(detection.is_null()) << r.report.dump(2);
  EXPECT_NE(detection["detail"].get<std::string>().find("motion/predicted"), std::string::npos) << detection.dump();
  // The line for motion/predicted (150 ms) plus its 20 ms deadline.
  EXPECT_DOUBLE_EQ(detection["limit"].get<double>(), 170.0);
  EXPECT_FALSE(Criterion(r.report, "kill motion-predictor", "mode_published").is_null());
  const auto recovery = Criterion(r.report, "restart motion-predictor", "recovery");
  ASSERT_FALSE(recovery.is_null());
  EXPECT_TRUE(recovery["pass"].get<bool>()) << recovery.dump();
  EXPECT_GT(recovery["value"].get<double>(), 1.0) << "it retracted, so recovering takes at least the 1 s clean";
}

TEST(Drill, AShortFreezeOfThePredictorIsRiddenThroughALongOneRetracts) {
  const DrillRun r = RunDrill("stop-predictor.yaml", "160");
  ASSERT_FALSE(r.report.is_null()) << r.output;
  EXPECT_EQ(r.report["verdict"], "PASS") << r.report.dump(2);
  const auto ridden = Criterion(r.report, "stop motion-predictor at 10.", "ridden_through");
  ASSERT_FALSE(ridden.is_null()) << "the 100 ms freeze is judged as one to ride through\n" << r.report.dump(2);
  EXPECT_TRUE(ridden["pass"].get<bool>()) << ridden.dump();
  const auto detection = Criterion(r.report, "stop motion-predictor at 16.", "detection");
  ASSERT_FALSE(detection.is_null()) << "the 400 ms freeze must be detected\n" << r.report.dump(2);
  EXPECT_TRUE(detection["pass"].get<bool>()) << detection.dump();
  const auto recovery = Criterion(r.report, "cont motion-predictor at 16.", "recovery");
  ASSERT_FALSE(recovery.is_null());
  EXPECT_TRUE(recovery["pass"].get<bool>()) << recovery.dump();
}

TEST(Drill, AScriptNamingANodeTheManifestDoesNotHaveIsRefused) {
  const std::string script = testing::WriteTempFile("bad-drill.yaml", R"(name: bad
duration_s: 20
steps:
  - {at_s: 10, action: kill, node: no-such-node}
)");
  NodeProcess drill("beatsync-drill", {script, "--no-plots"}, {{"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}});
  auto st = drill.WaitExit(30s);
  ASSERT_TRUE(st.has_value());
  EXPECT_NE(st->code, 0);
  EXPECT_NE(drill.AllOutput().find("steps[0].node: 'no-such-node' is not a node of manifest 'single-host'"), std::string::npos)
      << drill.AllOutput();
  const std::string bad_action = testing::WriteTempFile("bad-action.yaml", R"(name: bad
steps:
  - {at_s: 10, action: explode, node: robot}
)");
  NodeProcess drill2("beatsync-drill", {bad_action, "--no-plots"}, {{"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}});
  auto st2 = drill2.WaitExit(30s);
  ASSERT_TRUE(st2.has_value());
  EXPECT_NE(drill2.AllOutput().find("action"), std::string::npos) << drill2.AllOutput();
  EXPECT_NE(drill2.AllOutput().find("explode"), std::string::npos) << drill2.AllOutput();
}

}  // namespace
}  // namespace beatsync
