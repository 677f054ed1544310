// The registry of convective flux names: parse_flux and flux_name read the same table, so a
// new flux is added in one place and the error message lists it.
#include "aerohopf/flow/flux.hpp"

#include <string>
#include <vector>

#include "aerohopf/core/error.hpp"

namespace aerohopf::flow {

namespace {

struct FluxEntry {
  const char* name;
  FluxType type;
};

constexpr FluxEntry kFluxes[] = {
    {"osher", FluxType::Osher}, {"roe", FluxType::Roe}, {"roe-smooth", FluxType::RoeSmooth}};

std::string accepted_names() {
  std::string s;
  for (const std::string& name : flux_names()) {
    if (!s.empty()) s += ", ";
    s += name;
  }
  return s;
}

}  // namespace

std::vector<std::string> flux_names() {
  std::vector<std::string> names;
  for (const auto& e : kFluxes) names.emplace_back(e.name);
  return names;
}

FluxType parse_flux(const std::string& name) {
  for (const auto& e : kFluxes)
    if (name == e.name) return e.type;
  fail("unknown convective flux '{}': accepted values are {}", name, accepted_names());
}

const char* flux_name(FluxType t) {
  for (const auto& e : kFluxes)
    if (e.type == t) return e.name;
  fail("flux_name: invalid FluxType value {}", static_cast<int>(t));
}

}  // namespace aerohopf::flow
