#include "beatsync/launcher/cart_link.hpp"

#include <chrono>

#include "beatsync/common/process.hpp"

namespace beatsync::launch {

std::string CartLink::DefaultScript() { return std::string(BEATSYNC_SOURCE_DIR) + "/deploy/netns/two-carts.sh"; }

CartLink::CartLink(std::string prefix, std::string script) : prefix_(std::move(prefix)), script_(std::move(script)) {
  auto [check_rc, check_out] = Run({"check"});
  if (check_rc != 0) {
    reason_ = check_out.empty() ? "two-carts.sh check failed (exit " + std::to_string(check_rc) + ")" : check_out;
    return;
  }
  auto [up_rc, up_out] = Run({"up"});
  up_ = true;  // whatever it made, the destructor removes
  if (up_rc != 0) {
    reason_ = "two-carts.sh up failed (exit " + std::to_string(up_rc) + "): " + up_out;
    return;
  }
  available_ = true;
}

CartLink::~CartLink() {
  if (up_) Run({"down"});
}

std::pair<int, std::string> CartLink::Run(const std::vector<std::string>& args) const {
  SpawnOptions o;
  o.executable = script_;
  o.args = args;
  o.env = {Env()};
  std::unique_ptr<ChildProcess> child;
  try {
    child = ChildProcess::Spawn(o);
  } catch (const std::exception& e) {
    return {-1, e.what()};
  }
  std::string out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!child->OutputClosed() && std::chrono::steady_clock::now() < deadline)
    for (const auto& [is_err, line] : child->ReadLines(std::chrono::milliseconds(200))) out += (out.empty() ? "" : "\n") + line;
  const auto st = child->WaitFor(std::chrono::milliseconds(5000));
  if (!st) return {-1, "two-carts.sh " + (args.empty() ? std::string() : args[0]) + " did not end within 60 s: " + out};
  return {st->exited ? st->code : -1, out};
}

std::map<std::string, std::vector<std::string>> CartLink::RoleCommands() const {
  return {{"imaging-cart", {script_, "exec", "imaging"}}, {"robot-cart", {script_, "exec", "robot"}}};
}

}  // namespace beatsync::launch
