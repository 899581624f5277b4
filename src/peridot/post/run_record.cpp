#include "peridot/post/run_record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "peridot/core/error.hpp"

namespace peridot::post {

namespace fs = std::filesystem;

namespace {

using Json = nlohmann::json;

// j[key] of the type `what` (test: the JSON type it must have), or an InputError naming the
// file and the dotted key.
const Json& member(const Json& j, const std::string& key, const std::string& path,
                   const fs::path& file, bool (Json::*test)() const noexcept, const char* what) {
  const auto it = j.find(key);
  if (it == j.end())
    throw InputError(fmt::format(
        "'{}' has no key '{}': the run was written by an older Peridot, whose run.json holds no "
        "record of the model; run its deck again",
        file.string(), path));
  if (!((*it).*test)())
    throw InputError(
        fmt::format("'{}': key '{}' is not {}: the file is damaged", file.string(), path, what));
  return *it;
}

double number(const Json& j, const std::string& key, const std::string& path,
              const fs::path& file) {
  return member(j, key, path, file, &Json::is_number, "a number").get<double>();
}

std::string text(const Json& j, const std::string& key, const std::string& path,
                 const fs::path& file) {
  return member(j, key, path, file, &Json::is_string, "a string").get<std::string>();
}

Vec3 vec3(const Json& j, const std::string& key, const std::string& path, const fs::path& file) {
  const Json& v = member(j, key, path, file, &Json::is_array, "a list");
  if (v.size() != 3 ||
      !std::all_of(v.begin(), v.end(), [](const Json& x) { return x.is_number(); }))
    throw InputError(fmt::format("'{}': key '{}' is not a list of 3 numbers: the file is damaged",
                                 file.string(), path));
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

// Entry k of a list, which must be a map.
const Json& entry(const Json& list, std::size_t k, const std::string& at, const fs::path& file) {
  if (!list[k].is_object())
    throw InputError(
        fmt::format("'{}': key '{}' is not a map: the file is damaged", file.string(), at));
  return list[k];
}

}  // namespace

double RunRecord::min_spacing() const {
  double s = std::numeric_limits<double>::infinity();
  for (const auto& b : blocks) s = std::min(s, b.spacing);
  return blocks.empty() ? 0.0 : s;
}

double RunRecord::max_horizon() const {
  double h = 0;
  for (const auto& b : blocks) h = std::max(h, b.horizon);
  return h;
}

int RunRecord::block_index(const std::string& name) const {
  for (std::size_t b = 0; b < blocks.size(); ++b)
    if (blocks[b].name == name) return static_cast<int>(b);
  std::string names;
  for (const auto& b : blocks) names += (names.empty() ? "" : ", ") + b.name;
  throw InputError(
      fmt::format("the run has no block named '{}' ({} lists: {})", name, file.string(), names));
}

const RunMaterial& RunRecord::material(const std::string& name) const {
  for (const auto& m : materials)
    if (m.name == name) return m;
  std::string names;
  for (const auto& m : materials) names += (names.empty() ? "" : ", ") + m.name;
  throw InputError(
      fmt::format("the run has no material named '{}' ({} lists: {})", name, file.string(), names));
}

RunRecord read_run_record(const fs::path& out_dir) {
  RunRecord r;
  r.file = out_dir / "run.json";
  std::ifstream in(r.file);
  if (!in)
    throw InputError(
        fmt::format("'{}' does not exist: expected the record of `peridot run`", r.file.string()));
  const Json j = Json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw InputError(
        fmt::format("'{}' is not a JSON object: the file is damaged", r.file.string()));
  const fs::path& f = r.file;
  r.dimension = static_cast<int>(number(j, "dimension", "dimension", f));
  const Json& blocks = member(j, "blocks", "blocks", f, &Json::is_array, "a list");
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const std::string at = fmt::format("blocks[{}]", k);
    const Json& b = entry(blocks, k, at, f);
    RunBlock rb;
    rb.name = text(b, "name", at + ".name", f);
    rb.material = text(b, "material", at + ".material", f);
    rb.model = text(b, "model", at + ".model", f);
    rb.spacing = number(b, "spacing", at + ".spacing", f);
    rb.horizon = number(b, "horizon", at + ".horizon", f);
    const Json& nodes = member(b, "nodes", at + ".nodes", f, &Json::is_array, "a list");
    if (nodes.size() != 2 || !nodes[0].is_number_unsigned() || !nodes[1].is_number_unsigned())
      throw InputError(fmt::format("'{}': key '{}.nodes' is not [first, end): the file is damaged",
                                   f.string(), at));
    rb.first = nodes[0].get<std::uint64_t>();
    rb.end = nodes[1].get<std::uint64_t>();
    r.blocks.push_back(std::move(rb));
  }
  const Json& precracks = member(j, "precracks", "precracks", f, &Json::is_array, "a list");
  for (std::size_t k = 0; k < precracks.size(); ++k) {
    const std::string at = fmt::format("precracks[{}]", k);
    const Json& p = entry(precracks, k, at, f);
    r.precracks.push_back({vec3(p, "corner", at + ".corner", f), vec3(p, "edge1", at + ".edge1", f),
                           vec3(p, "edge2", at + ".edge2", f)});
  }
  const Json& sets = member(j, "node_sets", "node_sets", f, &Json::is_array, "a list");
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const std::string at = fmt::format("node_sets[{}]", k);
    const Json& e = entry(sets, k, at, f);
    RunNodeSet ns;
    ns.name = text(e, "name", at + ".name", f);
    for (const Json& b : member(e, "blocks", at + ".blocks", f, &Json::is_array, "a list"))
      ns.blocks.push_back(b.is_string() ? b.get<std::string>() : std::string());
    ns.nodes = static_cast<std::uint64_t>(number(e, "nodes", at + ".nodes", f));
    r.node_sets.push_back(std::move(ns));
  }
  // The materials and a 2D model's plane: post jintegral's (RunRecord::has_materials).
  r.has_materials = j.contains("materials");
  const Json& mats = r.has_materials
                         ? member(j, "materials", "materials", f, &Json::is_object, "a map")
                         : Json::object();
  for (const auto& [name, m] : mats.items()) {
    const std::string at = "materials." + name;
    if (!m.is_object())
      throw InputError(
          fmt::format("'{}': key '{}' is not a map: the file is damaged", f.string(), at));
    RunMaterial rm;
    rm.name = name;
    rm.model = text(m, "model", at + ".model", f);
    for (auto [key, v] : {std::pair{"bulk_modulus", &rm.bulk_modulus},
                          {"shear_modulus", &rm.shear_modulus},
                          {"youngs_modulus", &rm.youngs_modulus},
                          {"poissons_ratio", &rm.poissons_ratio},
                          {"critical_stretch", &rm.critical_stretch},
                          {"fracture_energy", &rm.fracture_energy}})
      if (m.contains(key)) *v = number(m, key, at + "." + key, f);
    r.materials.push_back(std::move(rm));
  }
  if (r.dimension == 2 && r.has_materials) {
    r.plane_strain = text(j, "plane", "plane", f) == "strain";
    r.thickness = number(j, "thickness", "thickness", f);
  }
  return r;
}

}  // namespace peridot::post
