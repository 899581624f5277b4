// The material registry: one line per model.
#include <fmt/format.h>

#include "peridot/material/lps.hpp"
#include "peridot/material/material.hpp"
#include "peridot/material/pmb.hpp"

namespace peridot {

namespace {
struct Entry {
  const char* name;
  std::unique_ptr<Material> (*make)(const MaterialParams&, const MaterialContext&);
};
template <class M>
std::unique_ptr<Material> make(const MaterialParams& p, const MaterialContext& ctx) {
  return std::make_unique<M>(p, ctx);
}
constexpr Entry kRegistry[] = {
    {"pmb", &make<PmbMaterial>},
    {"lps", &make<LpsMaterial>},
};
}  // namespace

std::unique_ptr<Material> make_material(const MaterialParams& params, const MaterialContext& ctx) {
  for (const Entry& e : kRegistry)
    if (params.model == e.name) return e.make(params, ctx);
  std::string known;
  for (const Entry& e : kRegistry) known += std::string(known.empty() ? "" : ", ") + e.name;
  throw InputError(params.loc,
                   fmt::format("unknown material model '{}' (known: {})", params.model, known));
}

std::vector<std::string> material_models() {
  std::vector<std::string> names;
  for (const Entry& e : kRegistry) names.emplace_back(e.name);
  return names;
}

}  // namespace peridot
