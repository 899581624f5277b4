// The Abaqus .inp reader: *NODE, *ELEMENT (linear tets and hexes; other solid types are kept
// to be refused by name), *NSET and *ELSET (GENERATE ranges too), names case-insensitive.
#include "peridot/geometry/inp_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <unordered_map>
#include <unordered_set>

namespace peridot::geometry {

namespace text {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string join(const std::vector<std::string>& names) {
  if (names.empty()) return "(none)";
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

}  // namespace text

namespace {

using text::join;
using text::trim;
using text::upper;

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (true) {
    const std::size_t comma = line.find(',', from);
    out.push_back(trim(std::string_view(line).substr(from, comma - from)));
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  if (out.size() > 1 && out.back().empty()) out.pop_back();  // a trailing comma
  return out;
}

bool parse_int(const std::string& s, std::int64_t& v) {
  const char* b = s.data() + (s.size() > 1 && s[0] == '+');
  const auto [end, ec] = std::from_chars(b, s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size();
}

bool parse_real(const std::string& s, double& v) {
  const char* b = s.data() + (s.size() > 1 && s[0] == '+');
  const auto [end, ec] = std::from_chars(b, s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(v);
}

// The linear solid types read, and their node counts; other C3D* types are solids not read.
int abaqus_nodes(const std::string& type) {
  static const std::map<std::string, int> kRead = {{"C3D4", 4},  {"C3D4H", 4}, {"C3D8", 8},
                                                   {"C3D8R", 8}, {"C3D8H", 8}, {"C3D8I", 8},
                                                   {"C3D8RH", 8}};
  const auto it = kRead.find(type);
  return it == kRead.end() ? 0 : it->second;
}

class InpReader {
 public:
  InpReader(const std::string& path, const SourceLoc& mesh_loc) : path_(path), key_(mesh_loc.key) {
    mesh_.case_insensitive = true;
    mesh_.set_word = "element or node set";
  }

  Mesh read() {
    std::ifstream in(path_);
    if (!in) throw InputError(SourceLoc{path_, 0, 0, key_}, "cannot open the mesh file");
    for (std::string text; std::getline(in, text);) {
      if (!text.empty() && text.back() == '\r') text.pop_back();
      lines_.push_back(std::move(text));
    }
    std::size_t i = 0;
    while (i < lines_.size()) {
      const std::string t = trim(lines_[i]);
      if (t.empty() || t.rfind("**", 0) == 0) {
        ++i;
        continue;
      }
      if (t[0] != '*')
        fail(i, fmt::format("a data line before any keyword: '{}' (keywords start with '*')",
                            t.substr(0, 40)));
      i = keyword(i);
    }
    resolve_element_sets();
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void fail(std::size_t i, const std::string& message) const {
    throw InputError(SourceLoc{path_, static_cast<int>(i + 1), 1, key_}, message);
  }

  // The data lines after keyword line i: up to the next keyword, comments skipped.
  std::size_t data_end(std::size_t i) const {
    std::size_t j = i + 1;
    while (j < lines_.size()) {
      const std::string t = trim(lines_[j]);
      if (!t.empty() && t[0] == '*' && t.rfind("**", 0) != 0) break;
      ++j;
    }
    return j;
  }
  bool is_data(std::size_t j) const {
    const std::string t = trim(lines_[j]);
    return !t.empty() && t.rfind("**", 0) != 0;
  }

  // Reads keyword line i and its data; returns the line after them.
  std::size_t keyword(std::size_t i) {
    std::vector<std::string> parts = split_commas(trim(lines_[i]).substr(1));
    std::string name;
    for (char c : parts[0])
      if (!std::isspace(static_cast<unsigned char>(c)))
        name += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    std::map<std::string, std::string> params;
    for (std::size_t k = 1; k < parts.size(); ++k) {
      if (parts[k].empty()) continue;
      const std::size_t eq = parts[k].find('=');
      std::string key = upper(trim(parts[k].substr(0, eq)));
      std::string value = eq == std::string::npos ? "" : trim(parts[k].substr(eq + 1));
      if (value.size() >= 2 && value.front() == '"' && value.back() == '"')
        value = value.substr(1, value.size() - 2);
      params[key] = value;
    }
    const std::size_t end = data_end(i);
    static const std::vector<std::string> kRefused = {
        "PART",    "ENDPART",   "ASSEMBLY", "ENDASSEMBLY", "INSTANCE",      "ENDINSTANCE",
        "INCLUDE", "NGEN",      "NCOPY",    "NFILL",       "NMAP",          "ELGEN",
        "ELCOPY",  "TRANSFORM", "SYSTEM",   "PARAMETER",   "NODALTHICKNESS"};
    if (std::find(kRefused.begin(), kRefused.end(), name) != kRefused.end())
      fail(i, fmt::format("*{} is not read: Peridot reads a flat input file of *NODE, *ELEMENT, "
                          "*ELSET and *NSET (in Abaqus/CAE, the model's attribute 'Do not use "
                          "parts and assemblies in input files' writes one)",
                          parts[0]));
    auto only = [&](const std::vector<std::string>& allowed) {
      for (const auto& [k, v] : params)
        if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
          fail(i, fmt::format("*{}: the parameter '{}' is not read (this reader takes {})",
                              parts[0], k, join(allowed)));
    };
    if (name == "NODE") {
      only({"NSET"});
      nodes(i, end, params.count("NSET") ? set_named(params["NSET"], i) : kNoSet);
    } else if (name == "ELEMENT") {
      only({"TYPE", "ELSET"});
      if (!params.count("TYPE") || params["TYPE"].empty())
        fail(i, "*ELEMENT needs TYPE= (e.g. TYPE=C3D8)");
      elements(i, end, upper(params["TYPE"]),
               params.count("ELSET") ? set_named(params["ELSET"], i) : kNoSet);
    } else if (name == "ELSET" || name == "NSET") {
      only({name, "GENERATE", "INTERNAL"});
      if (!params.count(name) || params[name].empty())
        fail(i, fmt::format("*{} needs {}=NAME", name, name));
      set_members(i, end, name == "ELSET", set_named(params[name], i), params.count("GENERATE"));
    }
    // Other keywords (materials, sections, steps, loads) say nothing of the geometry.
    return end;
  }

  // The index of the set of that name, a new one if there is none (Abaqus adds the members
  // of a set given twice).
  std::size_t set_named(const std::string& name, std::size_t i) {
    if (name.empty()) fail(i, "a set needs a name");
    for (std::size_t s = 0; s < mesh_.sets.size(); ++s)
      if (upper(mesh_.sets[s].name) == upper(name)) return s;
    mesh_.sets.push_back(Set{name, {}, {}});
    element_lines_.emplace_back();
    return mesh_.sets.size() - 1;
  }

  static constexpr std::size_t kNoSet = ~std::size_t{0};

  void nodes(std::size_t i, std::size_t end, std::size_t set) {
    for (std::size_t j = i + 1; j < end; ++j) {
      if (!is_data(j)) continue;
      const std::vector<std::string> v = split_commas(lines_[j]);
      if (v.size() < 3 || v.size() > 4)
        fail(j, fmt::format("*NODE: expected 'number, x, y, z' (or 'number, x, y'), got {} "
                            "entries",
                            v.size()));
      std::int64_t id;
      if (!parse_int(v[0], id) || id <= 0)
        fail(j, fmt::format("*NODE: '{}' is not a node number (a positive integer)", v[0]));
      Vec3 p{0, 0, 0};
      for (std::size_t d = 1; d < v.size(); ++d)
        if (!parse_real(v[d], p[static_cast<int>(d - 1)]))
          fail(j, fmt::format("*NODE: coordinate {} '{}' is not a finite number", d, v[d]));
      if (!mesh_.nodes.emplace(id, p).second) fail(j, fmt::format("node {} is defined twice", id));
      if (set != kNoSet) mesh_.sets[set].nodes.push_back(id);
    }
  }

  void elements(std::size_t i, std::size_t end, const std::string& type, std::size_t set) {
    const int per = abaqus_nodes(type);
    const bool solid = per > 0 || type.rfind("C3D", 0) == 0;
    for (std::size_t j = i + 1; j < end; ++j) {
      if (!is_data(j)) continue;
      // A line that ends with a comma continues on the next.
      const std::size_t first = j;
      std::string text = trim(lines_[j]);
      while (!text.empty() && text.back() == ',' && j + 1 < end) text += trim(lines_[++j]);
      const std::vector<std::string> v = split_commas(text);
      std::vector<std::int64_t> ids(v.size());
      for (std::size_t k = 0; k < v.size(); ++k)
        if (!parse_int(v[k], ids[k]) || ids[k] <= 0)
          fail(first, fmt::format("*ELEMENT: '{}' is not {} (a positive integer)", v[k],
                                  k == 0 ? "an element number" : "a node number"));
      if (per > 0 && ids.size() != static_cast<std::size_t>(per) + 1)
        fail(first, fmt::format("*ELEMENT, TYPE={}: expected the element number and {} node "
                                "numbers, got {} numbers",
                                type, per, ids.size()));
      if (ids.size() < 2) fail(first, "*ELEMENT: expected the element number and its nodes");
      if (!element_ids_.insert(ids[0]).second)
        fail(first, fmt::format("element {} is defined twice", ids[0]));
      if (solid) {
        Solid e;
        e.id = ids[0];
        e.nodes_per = per;
        e.type = type;
        e.line = static_cast<int>(first + 1);
        for (int k = 0; k < per; ++k) e.node[static_cast<std::size_t>(k)] = ids[k + 1];
        mesh_.solids.push_back(e);
      } else {
        mesh_.others.emplace(ids[0], std::vector<std::int64_t>(ids.begin() + 1, ids.end()));
        ++mesh_.other_types[type];
      }
      if (set != kNoSet) {
        mesh_.sets[set].elements.push_back(ids[0]);
        element_lines_[set].push_back(static_cast<int>(first + 1));
      }
    }
  }

  void set_members(std::size_t i, std::size_t end, bool elements, std::size_t index,
                   bool generate) {
    for (std::size_t j = i + 1; j < end; ++j) {
      if (!is_data(j)) continue;
      const std::vector<std::string> v = split_commas(lines_[j]);
      std::vector<std::int64_t> add;
      if (generate) {
        std::int64_t a = 0, b = 0, step = 1;
        if (v.size() < 2 || v.size() > 3 || !parse_int(v[0], a) || !parse_int(v[1], b) ||
            (v.size() == 3 && !parse_int(v[2], step)) || a <= 0 || b < a || step <= 0)
          fail(j, "GENERATE: expected 'first, last[, increment]', positive, first <= last");
        if ((b - a) / step > 100'000'000) fail(j, "GENERATE: more than 10^8 members");
        for (std::int64_t k = a; k <= b; k += step) add.push_back(k);
      } else {
        for (const std::string& item : v) {
          if (item.empty()) continue;
          std::int64_t id;
          if (parse_int(item, id) && id > 0) {
            add.push_back(id);
            continue;
          }
          // A set's name: its members.
          const auto other = std::find_if(mesh_.sets.begin(), mesh_.sets.end(), [&](const Set& s) {
            return upper(s.name) == upper(item);
          });
          if (other == mesh_.sets.end())
            fail(j, fmt::format("'{}' is neither {} number nor the name of a set defined above",
                                item, elements ? "an element" : "a node"));
          const std::vector<std::int64_t>& m = elements ? other->elements : other->nodes;
          add.insert(add.end(), m.begin(), m.end());
        }
      }
      Set& s = mesh_.sets[index];
      (elements ? s.elements : s.nodes)
          .insert((elements ? s.elements : s.nodes).end(), add.begin(), add.end());
      if (elements)
        element_lines_[index].insert(element_lines_[index].end(), add.size(),
                                     static_cast<int>(j + 1));
      else
        for (std::int64_t id : add)
          if (!mesh_.nodes.count(id))
            fail(j, fmt::format("*NSET {}: node {} is not defined (above)", s.name, id));
    }
  }

  // An element set may be given before its elements: its members are checked at the end.
  void resolve_element_sets() const {
    for (std::size_t s = 0; s < mesh_.sets.size(); ++s)
      for (std::size_t k = 0; k < mesh_.sets[s].elements.size(); ++k)
        if (!element_ids_.count(mesh_.sets[s].elements[k]))
          throw InputError(SourceLoc{path_, element_lines_[s][k], 1, key_},
                           fmt::format("*ELSET {}: element {} is not defined", mesh_.sets[s].name,
                                       mesh_.sets[s].elements[k]));
  }

  std::string path_, key_;
  std::vector<std::string> lines_;
  Mesh mesh_;
  std::unordered_set<std::int64_t> element_ids_;
  std::vector<std::vector<int>> element_lines_;  // per set: the line of each element member
};

}  // namespace

Mesh read_inp(const std::string& path, const SourceLoc& mesh_loc) {
  return InpReader(path, mesh_loc).read();
}

}  // namespace peridot::geometry
