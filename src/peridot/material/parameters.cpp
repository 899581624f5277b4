#include "peridot/material/parameters.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "peridot/material/material.hpp"

namespace peridot {

std::string ParamSpec::default_text() const {
  if (required) return "required";
  switch (type) {
    case Type::Number:
      return default_number ? fmt::format("{}", *default_number) : "–";
    case Type::Choice:
      return default_choice.empty() ? "–" : "`" + default_choice + "`";
    case Type::Flag:
      return default_flag ? "true" : "false";
    case Type::Table:
      return "–";
  }
  return "–";
}

std::string ParamSpec::constraint_text() const {
  if (type == Type::Choice) {
    std::string out;
    for (const auto& c : choices) out += (out.empty() ? "`" : ", `") + c + "`";
    return out;
  }
  if (type != Type::Number) return "";
  switch (range) {
    case Range::Any:
      return "";
    case Range::Positive:
      return "> 0";
    case Range::NonNegative:
      return "≥ 0";
    case Range::Fraction:
      return "0 ≤ x ≤ 1";
    case Range::Poisson:
      return "−1 < ν < 0.5";
  }
  return "";
}

std::string ParamSpec::type_text() const {
  switch (type) {
    case Type::Number:
      return "number";
    case Type::Choice:
      return "string";
    case Type::Flag:
      return "bool";
    case Type::Table:
      return "map";
  }
  return "";
}

ParamSpec number_param(std::string key, std::string unit, ParamSpec::Range range,
                       std::string meaning) {
  ParamSpec p;
  p.key = std::move(key);
  p.unit = std::move(unit);
  p.range = range;
  p.meaning = std::move(meaning);
  return p;
}

ParamSpec required(ParamSpec p) {
  p.required = true;
  return p;
}

ParamSpec with_default(ParamSpec p, double value) {
  p.default_number = value;
  return p;
}

ParamSpec choice_param(std::string key, std::vector<std::string> choices, std::string fallback,
                       std::string meaning) {
  ParamSpec p;
  p.key = std::move(key);
  p.type = ParamSpec::Type::Choice;
  p.choices = std::move(choices);
  p.default_choice = std::move(fallback);
  p.meaning = std::move(meaning);
  return p;
}

ParamSpec flag_param(std::string key, bool fallback, std::string meaning) {
  ParamSpec p;
  p.key = std::move(key);
  p.type = ParamSpec::Type::Flag;
  p.default_flag = fallback;
  p.meaning = std::move(meaning);
  return p;
}

ParamSpec table_param(std::string key, std::vector<ParamSpec> fields, std::string meaning) {
  ParamSpec p;
  p.key = std::move(key);
  p.type = ParamSpec::Type::Table;
  p.fields = std::move(fields);
  p.meaning = std::move(meaning);
  return p;
}

std::vector<ParamSpec> density_and_moduli_params() {
  using R = ParamSpec::Range;
  return {required(number_param("density", "kg/m³", R::Positive, "Mass density ρ.")),
          number_param("bulk_modulus", "Pa", R::Positive, "Bulk modulus K."),
          number_param("youngs_modulus", "Pa", R::Positive, "Young's modulus E."),
          number_param("shear_modulus", "Pa", R::Positive, "Shear modulus G."),
          number_param("poissons_ratio", "–", R::Poisson, "Poisson's ratio ν.")};
}

ParamSpec influence_param() {
  return choice_param("influence_function", {"constant", "linear", "inverse", "gaussian"},
                      "constant", "The bond weight ω(r): 1, 1 − r/δ, δ/r, exp(−(r/δ)²).");
}

ParamSpec thermal_expansion_param() {
  return with_default(number_param("thermal_expansion", "1/K", ParamSpec::Range::Any,
                                   "The expansion coefficient α: bonds see s − α ΔT."),
                      0.0);
}

ParamSpec weighted_volume_param(bool analytic) {
  if (!analytic)
    return choice_param("weighted_volume", {"numerical"}, "numerical",
                        "The lattice sum m = Σ ω|ξ|² V (the model's force states lack the surface "
                        "term the continuum value needs).");
  return choice_param("weighted_volume", {"numerical", "analytic"}, "numerical",
                      "The lattice sum m = Σ ω|ξ|² V, or the continuum value.");
}

ParamSpec failure_param(std::vector<std::string> criteria, std::vector<ParamSpec> extra) {
  using R = ParamSpec::Range;
  std::vector<ParamSpec> f = {
      number_param("critical_stretch", "–", R::Positive,
                   "A bond breaks for good once its stretch exceeds s₀."),
      number_param("fracture_energy", "J/m²", R::Positive,
                   "G₀; the critical stretch follows from it."),
      choice_param("criterion", std::move(criteria), "stretch", "The failure criterion.")};
  for (auto& e : extra) f.push_back(std::move(e));
  return table_param("failure", std::move(f),
                     "The failure law. Without `failure`, bonds never break.");
}

bool ParamValues::given(const std::string& key) const {
  const auto it = values_.find(key);
  return it != values_.end() && it->second.given;
}

const ParamValues::Value& ParamValues::at(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end())
    throw std::logic_error(
        fmt::format("material parameter '{}' is not declared or has no value "
                    "(at {})",
                    key, format_location(loc)));
  return it->second;
}

double ParamValues::number(const std::string& key) const {
  return at(key).number;
}
std::optional<double> ParamValues::optional_number(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return at(key).number;
}
const std::string& ParamValues::choice(const std::string& key) const {
  return at(key).text;
}
bool ParamValues::flag(const std::string& key) const {
  return at(key).flag;
}
const ParamValues& ParamValues::table(const std::string& key) const {
  const Value& v = at(key);
  if (!v.table) throw std::logic_error("material parameter '" + key + "' is not a table");
  return *v.table;
}
SourceLoc ParamValues::loc_of(const std::string& key) const {
  const auto it = values_.find(key);
  if (it != values_.end() && it->second.given) return it->second.loc;
  SourceLoc l = loc;
  l.key = l.key.empty() ? key : l.key + "." + key;
  return l;
}
void ParamValues::fail(const std::string& key, const std::string& message) const {
  throw InputError(loc_of(key), message);
}
std::vector<std::string> ParamValues::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : values_) out.push_back(k);
  return out;
}

void resolve_shared_params(MaterialParams& p) {
  const ParamValues& v = p.values;
  p.density = v.number("density");
  p.bulk_modulus = v.optional_number("bulk_modulus");
  p.youngs_modulus = v.optional_number("youngs_modulus");
  p.shear_modulus = v.optional_number("shear_modulus");
  p.poissons_ratio = v.optional_number("poissons_ratio");
  if (v.has("influence_function")) {
    const std::string& w = v.choice("influence_function");
    p.influence = w == "linear"     ? Influence::Linear
                  : w == "inverse"  ? Influence::Inverse
                  : w == "gaussian" ? Influence::Gaussian
                                    : Influence::Constant;
  }
  p.thermal_expansion = v.optional_number("thermal_expansion").value_or(0.0);
  p.analytic_weighted_volume =
      v.has("weighted_volume") && v.choice("weighted_volume") == "analytic";
  if (!v.has("failure")) return;
  const ParamValues& f = v.table("failure");
  const bool s = f.has("critical_stretch"), g = f.has("fracture_energy");
  if (s == g) throw InputError(f.loc, "give exactly one of critical_stretch or fracture_energy");
  p.failure.kind = s ? FailureParams::Kind::CriticalStretch : FailureParams::Kind::FractureEnergy;
  p.failure.value = f.number(s ? "critical_stretch" : "fracture_energy");
  const bool energy = f.has("criterion") && f.choice("criterion") == "energy";
  if (energy && s)
    f.fail("criterion",
           "the energy criterion derives the critical bond energy from G0: give "
           "fracture_energy instead of critical_stretch");
  p.failure.energy_criterion = energy;
  p.failure.alpha = f.optional_number("alpha").value_or(0.0);
  if (p.failure.alpha > 0 && energy)
    f.fail("alpha", "alpha applies to the stretch criterion, not to criterion: energy");
  p.failure.force_on_breaking_step =
      f.has("force_on_breaking_step") && f.flag("force_on_breaking_step");
}

}  // namespace peridot
