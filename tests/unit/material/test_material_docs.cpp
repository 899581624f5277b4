// docs/input-reference.md against the models' declarations of their deck keys
// (material/parameters.hpp): every registered model has its table, which lists exactly the keys it
// declares, each with the declared type, unit, default and constraints; the `failure` table lists
// every failure key of every model, with the models that take it.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "peridot/material/material.hpp"

using namespace peridot;

namespace {

using Row = std::map<std::string, std::string>;  // column header -> cell
using Table = std::map<std::string, Row>;        // key (without backticks) -> row

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

// Cells of a markdown table row; escaped pipes (\|) stay in their cell.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t k = 1; k < line.size(); ++k) {
    if (line[k] == '|' && line[k - 1] != '\\') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += line[k];
    }
  }
  return out;
}

// The tables of the `materials` section, by the ### heading above each (`pmb` -> "pmb").
std::map<std::string, Table> material_tables() {
  std::ifstream in(std::string(PERIDOT_SOURCE_DIR) + "/docs/input-reference.md");
  EXPECT_TRUE(in.good());
  std::map<std::string, Table> out;
  std::string line, heading;
  bool inside = false;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) {
      inside = line.find("`materials`") != std::string::npos;
      continue;
    }
    if (!inside) continue;
    if (line.rfind("### ", 0) == 0) {
      const auto a = line.find('`'), b = line.find('`', a + 1);
      heading = a == std::string::npos ? "" : line.substr(a + 1, b - a - 1);
      header.clear();
      continue;
    }
    if (line.rfind("|", 0) != 0 || heading.empty()) continue;
    const auto c = cells(line);
    if (header.empty()) {
      header = c;
      continue;
    }
    if (!c.empty() && c[0].rfind("---", 0) == 0) continue;
    Row row;
    for (std::size_t k = 0; k < c.size() && k < header.size(); ++k) row[header[k]] = c[k];
    std::string key = c.empty() ? "" : c[0];
    if (key.size() > 2 && key.front() == '`' && key.back() == '`')
      key = key.substr(1, key.size() - 2);
    out[heading][key] = row;
  }
  return out;
}

// A row's cell, or "(no column X)".
std::string cell(const Row& row, const std::string& column) {
  const auto it = row.find(column);
  return it == row.end() ? "(no column " + column + ")" : it->second;
}

void check_row(const std::string& where, const ParamSpec& s, const Row& row) {
  EXPECT_EQ(cell(row, "type"), s.type_text()) << where;
  EXPECT_EQ(cell(row, "unit"), s.unit) << where;
  EXPECT_EQ(cell(row, "default"), s.default_text()) << where;
  const std::string c = s.constraint_text();
  if (!c.empty()) {
    EXPECT_NE(cell(row, "constraints").find(c), std::string::npos)
        << where << ": constraints '" << cell(row, "constraints") << "' should say '" << c << "'";
  }
}

}  // namespace

TEST(MaterialDocs, TablesMatchTheDeclarations) {
  const auto tables = material_tables();
  std::map<std::string, std::set<std::string>> nested_models;  // table.key -> models declaring it
  for (const std::string& model : material_models()) {
    SCOPED_TRACE(model);
    ASSERT_TRUE(tables.count(model)) << "docs/input-reference.md has no table for model " << model;
    const Table& t = tables.at(model);
    const std::vector<ParamSpec>& specs = *material_parameters(model);
    std::set<std::string> declared = {"model"};
    for (const ParamSpec& s : specs) {
      declared.insert(s.key);
      ASSERT_TRUE(t.count(s.key)) << "the " << model << " table lacks '" << s.key << "'";
      check_row(model + "." + s.key, s, t.at(s.key));
      if (s.type != ParamSpec::Type::Table) continue;
      // A nested table's keys are documented in the table of that name.
      ASSERT_TRUE(tables.count(s.key)) << "docs/input-reference.md has no table '" << s.key << "'";
      const Table& sub = tables.at(s.key);
      for (const ParamSpec& f : s.fields) {
        const std::string where = model + "." + s.key + "." + f.key;
        ASSERT_TRUE(sub.count(f.key)) << "the " << s.key << " table lacks '" << f.key << "'";
        const Row& row = sub.at(f.key);
        check_row(where, f, row);
        if (row.count("models")) {
          const std::string& ms = row.at("models");
          EXPECT_TRUE(ms.rfind("all", 0) == 0 || ms.find("`" + model + "`") != std::string::npos)
              << where << ": the models column '" << ms << "' should name " << model;
        }
        nested_models[s.key + "." + f.key].insert(model);
      }
    }
    std::set<std::string> documented;
    for (const auto& [k, row] : t) documented.insert(k);
    EXPECT_EQ(documented, declared) << "the " << model << " table and its declaration differ";
    ASSERT_TRUE(t.count("model"));
    EXPECT_NE(cell(t.at("model"), "constraints").find("`" + model + "`"), std::string::npos);
  }
  // Every row of a nested table is some model's key, and a row naming its models names only
  // models that take it.
  for (const auto& [name, table] : tables) {
    bool nested = false;
    for (const auto& [key, models] : nested_models) nested |= key.rfind(name + ".", 0) == 0;
    if (!nested) continue;
    for (const auto& [key, row] : table) {
      SCOPED_TRACE(name + "." + key);
      ASSERT_TRUE(nested_models.count(name + "." + key)) << "documented but no model declares it";
      if (!row.count("models") || row.at("models").rfind("all", 0) == 0) continue;
      for (const std::string& model : material_models()) {
        if (row.at("models").find("`" + model + "`") == std::string::npos) continue;
        EXPECT_TRUE(nested_models.at(name + "." + key).count(model))
            << "the docs name " << model << " but it does not declare it";
      }
    }
  }
}
