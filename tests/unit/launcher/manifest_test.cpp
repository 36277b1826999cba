// Manifests resolved: a cart's manifest is the system's nodes of its roles with its environment
// (deploy/manifests/*-cart*.yaml); several run as one; a role's command wraps its nodes.
#include "beatsync/launcher/manifest.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>

#include "beatsync/common/error.hpp"
#include "beatsync/launcher/launcher.hpp"
#include "test_support.hpp"

namespace beatsync::launch {
namespace {

std::vector<std::string> Names(const Manifest& m) {
  std::vector<std::string> names;
  for (const auto& n : m.nodes) names.push_back(n.name);
  return names;
}

std::string Manifests() { return testing::SourceDir() + "/deploy/manifests/"; }

// A variable as the carts' two manifests run together set it, in both orders: {first, second}
// and {second, first}. The carts share their variables, so each must name it alike.
std::pair<std::string, std::string> CartsVariable(const std::string& first, const std::string& second, const std::string& key) {
  const auto run = [&](const std::string& a, const std::string& b) {
    return RunVariables(CombineManifests({LoadManifest(Manifests() + a), LoadManifest(Manifests() + b)}), {}).at(key);
  };
  return {run(first, second), run(second, first)};
}

TEST(Manifest, TheCartsSplitTheSingleHostSystemByRole) {
  const Manifest single = LoadManifest(Manifests() + "single-host.yaml");
  const Manifest imaging = LoadManifest(Manifests() + "imaging-cart.yaml");
  const Manifest robot = LoadManifest(Manifests() + "robot-cart.yaml");
  EXPECT_EQ(Names(imaging), (std::vector<std::string>{"simulator", "imaging", "ecg-detector"}));
  EXPECT_EQ(Names(robot), (std::vector<std::string>{"robot", "motion-predictor", "controller-primary", "controller-backup",
                                                    "haptic-master", "safety-monitor", "recorder"}));
  EXPECT_EQ(imaging.nodes.size() + robot.nodes.size(), single.nodes.size()) << "every node on one cart";
  for (const auto& n : imaging.nodes) {
    EXPECT_EQ(n.role, "imaging-cart");
    EXPECT_EQ(n.environment, (std::vector<std::string>{"BEATSYNC_DDS_PROFILE=${IMAGING_CART_DDS_PROFILE}",
                                                       "BEATSYNC_HOST=${IMAGING_CART_HOST}"}))
        << n.name;
  }
  for (const auto& n : robot.nodes)
    EXPECT_EQ(n.environment, (std::vector<std::string>{"BEATSYNC_DDS_PROFILE=${ROBOT_CART_DDS_PROFILE}", "BEATSYNC_HOST=${ROBOT_CART_HOST}"}));
  // The base's variables come first; the cart's own (its profile, MANIFEST) after, and win.
  const auto vars = RunVariables(robot, {});
  EXPECT_EQ(vars.at("ROBOT_CART_DDS_PROFILE"), "robot_cart");
  EXPECT_EQ(vars.at("ROBOT_CART_HOST"), "robot-cart");
  EXPECT_EQ(vars.at("MANIFEST"), "two-carts");
  EXPECT_EQ(vars.at("SCENARIO"), "bowthorpe2016-us") << "the base's defaults stay";
  EXPECT_TRUE(single.nodes.front().environment.empty());
  EXPECT_EQ(robot.epoch_delay_s, single.epoch_delay_s) << "the base's timing";
  EXPECT_EQ(robot.stop_grace_s, single.stop_grace_s);
}

TEST(Manifest, ADiscoveryServerCartStartsItsServerFirstOnItsOwnProfile) {
  const Manifest robot = LoadManifest(Manifests() + "robot-cart-ds.yaml");
  ASSERT_FALSE(robot.nodes.empty());
  EXPECT_EQ(robot.nodes.front().name, "discovery-server-robot");
  EXPECT_FALSE(robot.nodes.front().required) << "the other cart's server serves every client too";
  EXPECT_EQ(RunVariables(robot, {}).at("ROBOT_CART_DDS_PROFILE"), "robot_cart_ds");
  EXPECT_EQ(robot.nodes.size(), LoadManifest(Manifests() + "robot-cart.yaml").nodes.size() + 1);
}

TEST(Manifest, TheSecureManifestsGiveEveryNodeTheKeystoreAtNormalScheduling) {
  const Manifest single = LoadManifest(Manifests() + "single-host.yaml");
  for (const char* file : {"single-host-secure.yaml", "imaging-cart-secure.yaml", "robot-cart-secure.yaml"}) {
    const Manifest m = LoadManifest(Manifests() + file);
    ASSERT_FALSE(m.nodes.empty()) << file;
    for (const auto& n : m.nodes) {
      EXPECT_EQ(n.environment.front(), "BEATSYNC_SECURITY_DIR=${KEYSTORE}") << file << ": " << n.name;
      EXPECT_EQ(n.rt_priority, 0) << file << ": " << n.name << " (real_time: false)";
    }
    EXPECT_EQ(RunVariables(m, {}).at("KEYSTORE"), "/etc/beatsync/keystore") << file;
  }
  EXPECT_EQ(LoadManifest(Manifests() + "single-host-secure.yaml").nodes.size(), single.nodes.size());
  EXPECT_GT(single.nodes.front().rt_priority, 0) << "the base itself keeps its priorities";
}

TEST(Manifest, SeveralRunAsOneAndANodeTwiceIsRefused) {
  const Manifest both = CombineManifests(
      {LoadManifest(Manifests() + "imaging-cart.yaml"), LoadManifest(Manifests() + "robot-cart.yaml")});
  EXPECT_EQ(both.name, "imaging-cart+robot-cart");
  EXPECT_EQ(both.nodes.size(), 10u);
  EXPECT_EQ(both.nodes.front().name, "simulator");
  EXPECT_EQ(both.nodes.back().name, "recorder") << "the recorder starts last and stops first, as on one host";
  const auto vars = RunVariables(both, {});
  EXPECT_EQ(vars.at("IMAGING_CART_DDS_PROFILE"), "imaging_cart");
  EXPECT_EQ(vars.at("ROBOT_CART_DDS_PROFILE"), "robot_cart");
  // The frame writer's profile is the imaging cart's whichever cart comes last (their variables
  // are shared: a robot cart that left single-host's single_host_frames in force cut the
  // simulator off the cart link). Also with discovery servers, in either order.
  EXPECT_EQ(vars.at("FRAMES_DDS_PROFILE"), "imaging_cart_frames");
  const std::pair<std::string, std::string> frames{"imaging_cart_frames", "imaging_cart_frames"},
      frames_ds{"imaging_cart_ds_frames", "imaging_cart_ds_frames"};
  EXPECT_EQ(CartsVariable("imaging-cart.yaml", "robot-cart.yaml", "FRAMES_DDS_PROFILE"), frames);
  EXPECT_EQ(CartsVariable("imaging-cart-ds.yaml", "robot-cart-ds.yaml", "FRAMES_DDS_PROFILE"), frames_ds);
  EXPECT_EQ(RunVariables(LoadManifest(Manifests() + "single-host.yaml"), {}).at("FRAMES_DDS_PROFILE"), "single_host_frames");
  // The controllers' profile (UDP alone, no shared-memory port) is the robot cart's in either
  // order: single-host's single_host_controller, bound to 127.0.0.1, would share no transport
  // with the robot cart's other nodes.
  const std::pair<std::string, std::string> controller{"robot_cart_controller", "robot_cart_controller"},
      controller_ds{"robot_cart_ds_controller", "robot_cart_ds_controller"};
  EXPECT_EQ(CartsVariable("imaging-cart.yaml", "robot-cart.yaml", "CONTROLLER_DDS_PROFILE"), controller);
  EXPECT_EQ(CartsVariable("imaging-cart-ds.yaml", "robot-cart-ds.yaml", "CONTROLLER_DDS_PROFILE"), controller_ds);
  EXPECT_EQ(RunVariables(LoadManifest(Manifests() + "single-host.yaml"), {}).at("CONTROLLER_DDS_PROFILE"), "single_host_controller");
  try {
    CombineManifests({LoadManifest(Manifests() + "robot-cart.yaml"), LoadManifest(Manifests() + "single-host.yaml")});
    FAIL() << "the robot's node twice";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("node 'robot' is started by two of them"), std::string::npos) << e.what();
  }
}

TEST(Manifest, BadBaseRoleOrEnvironmentNamesTheFileAndKey) {
  auto error_of = [](const std::string& text) -> std::string {
    const std::string path = testing::WriteTempFile("cart.yaml", text);
    try {
      LoadManifest(path);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "(loaded)";
  };
  const std::string base = "base: " + Manifests() + "single-host.yaml\n";
  EXPECT_NE(error_of("name: x\nbase: nowhere.yaml\n").find("base"), std::string::npos);
  EXPECT_NE(error_of("name: x\nbase: nowhere.yaml\n").find("does not exist"), std::string::npos);
  const std::string no_role = error_of("name: x\n" + base + "roles: [robot-cart]\nnodes:\n  - {name: a, executable: a, role: single-host}\n");
  EXPECT_EQ(no_role, "(loaded)") << "robot-cart has nodes in the base";
  const std::string bad_role = error_of("name: x\n" + base + "roles: [tea-cart]\n");
  EXPECT_NE(bad_role.find("roles"), std::string::npos) << bad_role;
  EXPECT_NE(bad_role.find("tea-cart"), std::string::npos) << bad_role;
  const std::string no_nodes = error_of("name: x\nroles: [imaging-cart]\nnodes:\n  - {name: a, executable: a, role: robot-cart}\n");
  EXPECT_NE(no_nodes.find("no node has role 'imaging-cart'"), std::string::npos) << no_nodes;
  const std::string bad_env = error_of("name: x\nenvironment: [NOEQUALS]\nnodes:\n  - {name: a, executable: a}\n");
  EXPECT_NE(bad_env.find("environment"), std::string::npos) << bad_env;
  EXPECT_NE(bad_env.find("NOEQUALS"), std::string::npos) << bad_env;
  // A standby the roles left out.
  const std::string lone = error_of("name: x\nroles: [robot-cart]\nnodes:\n  - {name: a, executable: a, role: robot-cart, standby: b}\n"
                                    "  - {name: b, executable: b, role: imaging-cart}\n");
  EXPECT_NE(lone.find("standby 'b' is not another node"), std::string::npos) << lone;
}

TEST(Manifest, ARoleCommandIsItsWords) {
  const auto [role, words] = ParseRoleCommand("imaging-cart=deploy/netns/two-carts.sh  exec imaging", "--role-command");
  EXPECT_EQ(role, "imaging-cart");
  EXPECT_EQ(words, (std::vector<std::string>{"deploy/netns/two-carts.sh", "exec", "imaging"}));
  EXPECT_THROW(ParseRoleCommand("tea-cart=x", "--role-command"), InputError);
  EXPECT_THROW(ParseRoleCommand("robot-cart=  ", "--role-command"), InputError);
  EXPECT_THROW(ParseRoleCommand("robot-cart", "--role-command"), InputError);
}

}  // namespace
}  // namespace beatsync::launch
