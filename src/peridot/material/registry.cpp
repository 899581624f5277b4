// The material registry: one line per model, naming its class. A model class provides
//   Model(const MaterialParams&, const MaterialContext&)   builds it for one block
//   static std::vector<ParamSpec> parameters()             its deck keys (material/parameters.hpp)
// and overrides what it needs of the Material interface (material/material.hpp).
#include <fmt/format.h>

#include "peridot/material/correspondence.hpp"
#include "peridot/material/elastic_plastic.hpp"
#include "peridot/material/lps.hpp"
#include "peridot/material/material.hpp"
#include "peridot/material/pmb.hpp"
#include "peridot/material/viscoelastic.hpp"

namespace peridot {

namespace {
struct Entry {
  const char* name;
  std::unique_ptr<Material> (*make)(const MaterialParams&, const MaterialContext&);
  std::vector<ParamSpec> (*parameters)();
};
template <class M>
std::unique_ptr<Material> make(const MaterialParams& p, const MaterialContext& ctx) {
  return std::make_unique<M>(p, ctx);
}
template <class M>
constexpr Entry entry(const char* name) {
  return {name, &make<M>, &M::parameters};
}
constexpr Entry kRegistry[] = {
    entry<PmbMaterial>("pmb"),
    entry<LpsMaterial>("lps"),
    entry<ElasticPlasticMaterial>("elastic_plastic"),
    entry<ViscoelasticMaterial>("viscoelastic"),
    entry<CorrespondenceMaterial>("correspondence"),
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

const std::vector<ParamSpec>* material_parameters(const std::string& model) {
  // Built once: the declarations are constant.
  static const std::vector<std::vector<ParamSpec>> all = [] {
    std::vector<std::vector<ParamSpec>> out;
    for (const Entry& e : kRegistry) out.push_back(e.parameters());
    return out;
  }();
  for (std::size_t k = 0; k < std::size(kRegistry); ++k)
    if (model == kRegistry[k].name) return &all[k];
  return nullptr;
}

}  // namespace peridot
