// The deck's discretization section: dimension, spacing, horizon, partial volumes, periodic cells.
#include <fmt/format.h>

#include "peridot/config/deck_sections.hpp"

namespace peridot::config::deck {

namespace {

// discretization.periodic: a list of axes ([x, y, z], any subset), or a map of them and the
// cell's strain rate ({axes: [x, y, z], strain_rate: 250}).
void read_periodic(const MapReader& d, config::Discretization& disc) {
  YAML::Node axes = d.value("periodic");
  std::string key = d.key_path("periodic");
  disc.periodic_loc = d.loc("periodic");
  if (axes.IsMap()) {
    MapReader p = d.map("periodic", {"axes", "strain_rate"});
    if (!p.has("axes"))
      p.fail("axes", "required key is missing (expected a list of axes, as [x, y, z])");
    disc.periodic_strain_rate = p.number("strain_rate", 0.0);
    axes = p.value("axes");
    key = p.key_path("axes");
    disc.periodic_loc = p.loc("axes");
  }
  if (!axes.IsSequence() || axes.size() == 0)
    throw InputError(disc.periodic_loc, "expected a list of axes, as [x, y, z] or [x]");
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& a : axes) {
    const SourceLoc at = location_of(a, d.file(), key);
    const std::string name = a.IsScalar() ? a.Scalar() : std::string();
    const int axis = name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1;
    if (axis < 0)
      throw InputError(at, fmt::format("expected x, y or z, got {}",
                                       a.IsScalar() ? "'" + name + "'"
                                                    : std::string(a.IsMap() ? "a map" : "a list")));
    if (disc.periodic[static_cast<std::size_t>(axis)])
      throw InputError(at, fmt::format("axis {} is listed twice", name));
    if (axis == 2 && disc.dimension == 2)
      throw InputError(at,
                       "a 2D model (dimension: 2) has one layer of nodes in z: only x and y can "
                       "be periodic");
    disc.periodic[static_cast<std::size_t>(axis)] = true;
    list.push_back(name);
  }
  YAML::Node rec(YAML::NodeType::Map);
  rec["axes"] = list;
  rec["strain_rate"] = disc.periodic_strain_rate;
  d.record("periodic", rec);
}

}  // namespace

void read_discretization(const MapReader& top, Config& c) {
  MapReader d = top.map("discretization",
                        {"spacing", "horizon_factor", "horizon", "jitter", "seed", "dimension",
                         "thickness", "plane", "partial_volume", "surface_correction", "periodic"});
  auto& disc = c.discretization;
  disc.dimension = static_cast<int>(d.integer("dimension", 3, 2));
  if (disc.dimension != 2 && disc.dimension != 3)
    d.fail("dimension", fmt::format("expected 2 or 3, got {}", disc.dimension));
  if (disc.dimension == 2) {
    disc.thickness = d.positive("thickness");
    disc.thickness_loc = d.loc("thickness");
    const std::string plane = d.string("plane", "stress");
    if (plane != "stress" && plane != "strain")
      d.fail("plane", fmt::format("expected 'stress' or 'strain', got '{}'{}", plane,
                                  did_you_mean(plane, {"stress", "strain"})));
    disc.plane_strain = plane == "strain";
  } else {
    for (const char* k : {"thickness", "plane"})
      if (d.has(k)) d.fail(k, "only for 2D models (dimension: 2)");
  }
  const std::string pv = d.string("partial_volume", "none");
  if (pv != "none" && pv != "linear" && pv != "overlap")
    d.fail("partial_volume", fmt::format("expected 'none', 'linear' or 'overlap', got '{}'{}", pv,
                                         did_you_mean(pv, {"none", "linear", "overlap"})));
  disc.partial_volume = pv == "linear"    ? Discretization::PartialVolume::Linear
                        : pv == "overlap" ? Discretization::PartialVolume::Overlap
                                          : Discretization::PartialVolume::None;
  if (d.has("surface_correction")) {
    const YAML::Node sc = d.node()["surface_correction"];
    bool on = false;
    if (!sc.IsScalar() || !YAML::convert<bool>::decode(sc, on))
      d.fail("surface_correction", "expected true or false");
    disc.surface_correction = on;
  }
  d.record("surface_correction", YAML::Node(disc.surface_correction));
  c.discretization.spacing = d.positive("spacing");
  c.discretization.horizon_factor = d.positive("horizon_factor", 3.015);
  c.discretization.horizon = d.optional_positive("horizon");
  c.discretization.spacing_loc = d.loc("spacing");
  c.discretization.horizon_loc = d.loc(d.has("horizon") ? "horizon" : "horizon_factor");
  c.discretization.jitter = d.number("jitter", 0.0);
  if (c.discretization.jitter < 0 || c.discretization.jitter >= 0.5)
    d.fail("jitter", fmt::format("expected a fraction of the spacing in [0, 0.5), got {}",
                                 c.discretization.jitter));
  c.discretization.seed = static_cast<std::uint64_t>(d.integer("seed", 1, 0));
  if (d.has("periodic")) read_periodic(d, disc);
}

}  // namespace peridot::config::deck
