// --json PATH for the offline tools: the result as JSON into PATH, or with "-" onto stdout,
// which then holds the JSON alone (the tool's text report goes to stderr).
#pragma once

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <string>

#include "beatsync/common/error.hpp"

namespace beatsync {

inline void WriteJson(const std::string& path, const nlohmann::json& j) {
  if (path.empty()) return;
  if (path == "-") {
    std::cout << j.dump(2) << std::endl;
    return;
  }
  std::ofstream out(path);
  if (!out) throw InputError("cannot write --json file '" + path + "'");
  out << j.dump(2) << "\n";
  if (!out) throw InputError("cannot write --json file '" + path + "'");
}

}  // namespace beatsync
