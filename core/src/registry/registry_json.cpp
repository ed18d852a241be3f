// The registry as JSON: what `gridfuse plugins --json` prints and `gridfuse.plugins()` returns.

#include <nlohmann/json.hpp>

#include "gridfuse/registry/registry.hpp"

namespace gridfuse {

namespace {

using Json = nlohmann::ordered_json;

Json paramJson(const ParamSpec& s) {
  Json q{{"name", s.name},
         {"type", toString(s.type)},
         {"unit", s.unit},
         {"default", s.default_value},
         {"description", s.description}};
  if (s.min) q["min"] = *s.min;
  if (s.max) q["max"] = *s.max;
  if (!s.choices.empty()) q["choices"] = s.choices;
  return q;
}

}  // namespace

std::string registryJson(const PluginRegistry& registry) {
  Json out;
  out["search_path"] = Json::array();
  for (const auto& d : registry.searchPath()) out["search_path"].push_back(d.string());
  out["plugins"] = Json::array();
  for (const auto& e : registry.plugins()) {
    Json p{{"name", e.info.name},
           {"kind", toString(e.info.kind)},
           {"version", e.info.version},
           {"summary", e.info.summary},
           {"file", e.file.string()}};
    p["params"] = Json::array();
    for (const auto& s : e.info.params) p["params"].push_back(paramJson(s));
    out["plugins"].push_back(p);
  }
  out["rejected"] = Json::array();
  for (const auto& r : registry.rejected()) {
    out["rejected"].push_back({{"file", r.file.string()}, {"reason", r.detail}});
  }
  return out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace gridfuse
