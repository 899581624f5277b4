#include "peridot/config/material_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "peridot/config/deck_sections.hpp"
#include "peridot/config/reader.hpp"

namespace peridot::config {

namespace {

// The declaration of the table at path (a list of table keys from the top of the material's
// map) within specs, or null.
const std::vector<ParamSpec>* table_at(const std::vector<ParamSpec>& specs,
                                       const std::vector<std::string>& path) {
  const std::vector<ParamSpec>* at = &specs;
  for (const auto& key : path) {
    const auto it = std::find_if(at->begin(), at->end(), [&](const ParamSpec& p) {
      return p.key == key && p.type == ParamSpec::Type::Table;
    });
    if (it == at->end()) return nullptr;
    at = &it->fields;
  }
  return at;
}

const ParamSpec* spec_at(const std::vector<ParamSpec>& specs, const std::vector<std::string>& path,
                         const std::string& key) {
  const auto* t = table_at(specs, path);
  if (!t) return nullptr;
  const auto it =
      std::find_if(t->begin(), t->end(), [&](const ParamSpec& p) { return p.key == key; });
  return it == t->end() ? nullptr : &*it;
}

std::string quoted(const std::vector<std::string>& names, const char* last) {
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k > 0) out += k + 1 == names.size() ? last : ", ";
    out += "'" + names[k] + "'";
  }
  return out;
}

// The models other than `model` that declare key at path (and, for a choice, take `value`).
std::vector<std::string> other_models(const std::string& model,
                                      const std::vector<std::string>& path, const std::string& key,
                                      const std::string* value = nullptr) {
  std::vector<std::string> out;
  for (const auto& name : material_models()) {
    if (name == model) continue;
    const ParamSpec* s = spec_at(*material_parameters(name), path, key);
    if (!s) continue;
    if (value && std::find(s->choices.begin(), s->choices.end(), *value) == s->choices.end())
      continue;
    out.push_back(name);
  }
  return out;
}

std::string only_for(const std::string& what, const std::vector<std::string>& models,
                     const std::string& model) {
  return fmt::format("{} is implemented for model{} {} only, not '{}'", what,
                     models.size() > 1 ? "s" : "", quoted(models, " and "), model);
}

std::string range_error(const ParamSpec& s, double d) {
  switch (s.range) {
    case ParamSpec::Range::Positive:
      return fmt::format("expected a positive number, got {}", d);
    case ParamSpec::Range::NonNegative:
      return fmt::format("expected {} >= 0, got {}", s.key, d);
    case ParamSpec::Range::Fraction:
      return fmt::format("expected a value in [0, 1], got {}", d);
    case ParamSpec::Range::Poisson:
      return fmt::format("expected a value in (-1, 0.5), got {}", d);
    case ParamSpec::Range::Any:
      break;
  }
  return "";
}

bool in_range(const ParamSpec& s, double d) {
  switch (s.range) {
    case ParamSpec::Range::Any:
      return true;
    case ParamSpec::Range::Positive:
      return d > 0;
    case ParamSpec::Range::NonNegative:
      return d >= 0;
    case ParamSpec::Range::Fraction:
      return d >= 0 && d <= 1;
    case ParamSpec::Range::Poisson:
      return d > -1.0 && d < 0.5;
  }
  return true;
}

std::vector<std::string> keys_of(const std::vector<ParamSpec>& specs) {
  std::vector<std::string> out;
  for (const auto& s : specs) out.push_back(s.key);
  return out;
}

MapReader::Explain explain_for(const std::string& model, const std::vector<std::string>& path) {
  return [model, path](const std::string& key) -> std::optional<std::string> {
    const auto others = other_models(model, path, key);
    if (others.empty()) return std::nullopt;
    return only_for(fmt::format("'{}'", key), others, model);
  };
}

ParamValues read_table(const MapReader& r, const std::vector<ParamSpec>& specs,
                       const std::string& model, std::vector<std::string> path) {
  ParamValues out;
  out.loc = r.loc();
  for (const ParamSpec& s : specs) {
    ParamValues::Value v;
    v.given = r.has(s.key);
    v.loc = r.loc(s.key);
    if (!v.given && s.required)
      r.fail(s.key, fmt::format("required key is missing (expected {})",
                                s.type == ParamSpec::Type::Table        ? "a map"
                                : s.range == ParamSpec::Range::Positive ? "a positive number"
                                : s.type == ParamSpec::Type::Number     ? "a number"
                                                                        : "a " + s.type_text()));
    switch (s.type) {
      case ParamSpec::Type::Number:
        if (v.given) {
          v.number = r.number(s.key);
          if (!in_range(s, v.number)) r.fail(s.key, range_error(s, v.number));
        } else if (s.default_number) {
          v.number = r.number(s.key, *s.default_number);
        } else {
          continue;
        }
        break;
      case ParamSpec::Type::Choice:
        if (v.given) {
          v.text = r.string(s.key);
          if (std::find(s.choices.begin(), s.choices.end(), v.text) == s.choices.end()) {
            auto sub = path;
            const auto others = other_models(model, sub, s.key, &v.text);
            if (!others.empty())
              r.fail(s.key, only_for(fmt::format("{} '{}'", s.key, v.text), others, model));
            r.fail(s.key, fmt::format("expected {}, got '{}'{}",
                                      s.choices.size() == 2 ? quoted(s.choices, " or ")
                                                            : "one of " + quoted(s.choices, ", "),
                                      v.text, did_you_mean(v.text, s.choices)));
          }
        } else if (!s.default_choice.empty()) {
          v.text = r.string(s.key, s.default_choice);
        } else {
          continue;
        }
        break;
      case ParamSpec::Type::Flag:
        v.flag = s.default_flag;
        if (v.given) {
          const YAML::Node n = r.value(s.key);
          if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v.flag))
            r.fail(s.key, "expected true or false");
        }
        r.record(s.key, YAML::Node(v.flag));
        break;
      case ParamSpec::Type::Table: {
        if (!v.given) continue;
        auto sub = path;
        sub.push_back(s.key);
        const MapReader t = r.map(s.key, keys_of(s.fields), explain_for(model, sub));
        v.table = std::make_shared<ParamValues>(read_table(t, s.fields, model, sub));
        break;
      }
    }
    out.set(s.key, std::move(v));
  }
  return out;
}

}  // namespace

MaterialParams read_material(const YAML::Node& node, const std::string& name,
                             const std::string* file, YAML::Node out) {
  const std::string path = "materials." + name;
  const auto models = material_models();
  std::string model;
  // A missing key of a const map is an invalid node, which throws if asked its type.
  if (node.IsMap() && node["model"].IsDefined() && node["model"].IsScalar())
    model = node["model"].Scalar();
  const std::vector<ParamSpec>* specs = material_parameters(model);
  std::vector<std::string> allowed = {"model"};
  if (specs) {
    for (const auto& k : keys_of(*specs)) allowed.push_back(k);
  } else {
    // An unknown or missing model: accept any model's keys, so that the model is what the
    // error names.
    for (const auto& m : models)
      for (const auto& k : keys_of(*material_parameters(m)))
        if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) allowed.push_back(k);
  }
  const MapReader r(node, path, file, out, allowed, explain_for(model, {}));
  MaterialParams p;
  p.name = name;
  p.loc = r.loc();
  p.model = r.string("model");
  if (!specs) {
    std::string known;
    for (const auto& k : models) known += (known.empty() ? "" : ", ") + k;
    r.fail("model", fmt::format("unknown material model '{}'{}; known: {}", p.model,
                                did_you_mean(p.model, models), known));
  }
  p.values = read_table(r, *specs, p.model, {});
  p.values.loc = p.loc;
  resolve_shared_params(p);
  return p;
}

// The deck's materials section: one read_material per named entry.
void deck::read_materials(const MapReader& top, Config& c) {
  const std::string* file = top.file();
  if (!top.has("materials")) top.fail("materials", "required key is missing (expected a map)");
  const YAML::Node& mats = top.node()["materials"];
  if (!mats.IsMap() || mats.size() == 0)
    throw InputError(top.loc("materials"), "expected a map of named materials");
  YAML::Node mout(YAML::NodeType::Map);
  top.record("materials", mout);
  for (auto it = mats.begin(); it != mats.end(); ++it) {
    const std::string name = it->first.Scalar();
    YAML::Node o(YAML::NodeType::Map);
    top.out()["materials"][name] = o;
    MaterialParams p = read_material(it->second, name, file, top.out()["materials"][name]);
    c.materials.push_back(std::move(p));
  }
}

}  // namespace peridot::config
