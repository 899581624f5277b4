#pragma once
// The deck keys of a material model, declared by the model itself. The deck reader
// (config/deck.cpp) checks a material's map against its model's declaration generically: unknown
// keys with "did you mean" (or which models take the key), types, ranges, choices and defaults,
// every error naming the file, line and dotted key. docs/input-reference.md tabulates the same
// declarations, and tests/unit/material/test_material_docs.cpp checks that the tables and the
// declarations agree.
//
// A model's constructor reads its values from MaterialParams::values (ParamValues) and checks what
// involves more than one key (exactly two elastic moduli, one of critical_stretch or
// fracture_energy...), failing with ParamValues::fail, which names the key's deck location.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "peridot/core/error.hpp"

namespace peridot {

struct ParamSpec {
  enum class Type { Number, Choice, Flag, Table };
  // Number ranges: any finite number, > 0, >= 0, in [0, 1], Poisson's (-1, 0.5).
  enum class Range { Any, Positive, NonNegative, Fraction, Poisson };
  std::string key;
  Type type = Type::Number;
  std::string unit = "–";
  bool required = false;
  // Default of an optional key; none: the key is simply absent when not given.
  std::optional<double> default_number;  // Number
  std::string default_choice;            // Choice ("" : absent when not given)
  bool default_flag = false;             // Flag
  Range range = Range::Any;
  std::vector<std::string> choices;  // Choice
  std::vector<ParamSpec> fields;     // Table
  std::string meaning;               // one line, as the docs say it

  // What docs/input-reference.md shows in its "default" column: required, – (absent), the value.
  std::string default_text() const;
  // What it shows in its "constraints" column for numbers and choices.
  std::string constraint_text() const;
  std::string type_text() const;  // number, string, bool, map
};

// Builders that read like the declaration tables.
ParamSpec number_param(std::string key, std::string unit, ParamSpec::Range range,
                       std::string meaning);
ParamSpec required(ParamSpec p);
ParamSpec with_default(ParamSpec p, double value);
ParamSpec choice_param(std::string key, std::vector<std::string> choices, std::string fallback,
                       std::string meaning);
ParamSpec flag_param(std::string key, bool fallback, std::string meaning);
ParamSpec table_param(std::string key, std::vector<ParamSpec> fields, std::string meaning);

// Declarations several models share.
std::vector<ParamSpec> density_and_moduli_params();  // density, the four elastic moduli
ParamSpec influence_param();
ParamSpec thermal_expansion_param();
ParamSpec weighted_volume_param(bool analytic = true);  // false: `numerical` only
// failure: {critical_stretch | fracture_energy, criterion, ...}; extra: model-specific keys.
ParamSpec failure_param(std::vector<std::string> criteria, std::vector<ParamSpec> extra = {});

// The values one material's map gave, checked against its declaration. Keys not given hold their
// declared default (given() false); keys without a default are absent (has() false).
class ParamValues {
 public:
  struct Value {
    double number = 0;
    std::string text;  // Choice
    bool flag = false;
    bool given = false;
    SourceLoc loc;  // of the value (of the enclosing map when not given)
    std::shared_ptr<ParamValues> table;
  };
  SourceLoc loc;  // of the map itself

  bool has(const std::string& key) const { return values_.count(key) != 0; }
  bool given(const std::string& key) const;
  double number(const std::string& key) const;
  std::optional<double> optional_number(const std::string& key) const;
  const std::string& choice(const std::string& key) const;
  bool flag(const std::string& key) const;
  const ParamValues& table(const std::string& key) const;
  SourceLoc loc_of(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  void set(const std::string& key, Value v) { values_[key] = std::move(v); }
  std::vector<std::string> keys() const;

 private:
  const Value& at(const std::string& key) const;
  std::map<std::string, Value> values_;
};

}  // namespace peridot
