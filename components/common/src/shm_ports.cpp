#include "beatsync/common/shm_ports.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <system_error>

namespace beatsync {

StaleShmPorts RemoveStaleShmPorts(int domain, const std::string& shm_dir, const std::string& proc_dir) {
  namespace fs = std::filesystem;
  StaleShmPorts out;
  std::error_code ec;
  const std::string prefix = "fastrtps_port";
  std::vector<std::string> ports;
  for (const auto& e : fs::directory_iterator(shm_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || name.size() == prefix.size()) continue;
    if (name.size() > prefix.size() + 6 || name.find_first_not_of("0123456789", prefix.size()) != std::string::npos)
      continue;  // _el and _sl lock files, and no port number
    // RTPS port numbers: 7400 + 250 * domain + offset (offset < 250).
    const long port = std::stol(name.substr(prefix.size()));
    if (domain >= 0 && (port < 7400 + 250L * domain || port >= 7400 + 250L * (domain + 1))) continue;
    ports.push_back(name);
  }
  if (ec) {
    out.not_checked = shm_dir + ": " + ec.message();
    return out;
  }
  if (ports.empty()) return out;
  // Every segment some process maps, by its path in /proc/<pid>/maps.
  const std::string dir = fs::path(shm_dir).lexically_normal().string() + "/";
  std::set<std::string> mapped;
  for (const auto& e : fs::directory_iterator(proc_dir, ec)) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(e.path() / "maps");
    std::string line;
    // A process that ended meanwhile, a kernel thread (empty maps) or one not ours to read (this
    // host's init) yields no line.
    while (std::getline(maps, line)) {
      const auto at = line.find(dir + prefix);
      if (at == std::string::npos) continue;
      std::string name = line.substr(at + dir.size());
      name = name.substr(0, name.find_first_of(" \t"));
      mapped.insert(name);
    }
  }

  for (const auto& name : ports) {
    if (mapped.count(name)) continue;
    for (const std::string& f : {name, "sem." + name + "_mutex", name + "_el", name + "_sl"})
      fs::remove(fs::path(shm_dir) / f, ec);
    out.removed.push_back(name);
  }
  return out;
}

}  // namespace beatsync
