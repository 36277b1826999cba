// The two carts on one machine: two network namespaces joined by the cart link, made and
// removed by deploy/netns/two-carts.sh (docs/operations.md, "Two carts"). While a CartLink
// lives the namespaces exist; its destructor removes them, also after a failed run.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace beatsync::launch {

class CartLink {
 public:
  // `prefix` names the namespaces (BEATSYNC_NETNS_PREFIX), so that runs side by side do not
  // meet. Checks and brings the link up; available() says whether it could.
  explicit CartLink(std::string prefix, std::string script = DefaultScript());
  ~CartLink();
  CartLink(const CartLink&) = delete;
  CartLink& operator=(const CartLink&) = delete;

  static std::string DefaultScript();  // the source tree's deploy/netns/two-carts.sh
  bool available() const { return available_; }
  // Why not (two-carts.sh check's answer: not root, no ip or nft, ...).
  const std::string& unavailable_reason() const { return reason_; }
  // two-carts.sh with these arguments: its exit code and output (stdout and stderr).
  std::pair<int, std::string> Run(const std::vector<std::string>& args) const;
  // The launcher's role commands: each cart's nodes under `two-carts.sh exec CART`.
  std::map<std::string, std::vector<std::string>> RoleCommands() const;
  // The environment the role commands need (the prefix).
  std::pair<std::string, std::string> Env() const { return {"BEATSYNC_NETNS_PREFIX", prefix_}; }
  const std::string& script() const { return script_; }

 private:
  std::string prefix_;
  std::string script_;
  bool up_ = false;
  bool available_ = false;
  std::string reason_;
};

}  // namespace beatsync::launch
