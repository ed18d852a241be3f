#include <iostream>

#include "cli.hpp"

namespace gridfuse::cli {

SearchPath searchPath(const std::vector<std::string>& plugin_paths, const SessionConfig* session) {
  SearchPath sp;
  for (const auto& p : plugin_paths) sp.cli.emplace_back(p);
  if (session) sp.session = session->plugin_paths;
  return sp;
}

int emit(const nlohmann::ordered_json& fields, bool json) {
  if (json) {
    std::cout << fields.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    for (const auto& [k, v] : fields.items())
      std::cout << k << ": " << (v.is_string() ? v.get<std::string>() : v.dump()) << "\n";
  }
  return kOk;
}

}  // namespace gridfuse::cli
