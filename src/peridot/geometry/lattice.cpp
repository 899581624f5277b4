#include "peridot/geometry/lattice.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "peridot/core/error.hpp"

namespace peridot::geometry {

LatticeGrid lattice_grid(const Shape& shape, double dx, double thickness) {
  const Aabb b = shape.bounds();
  LatticeGrid g;
  g.dx = dx;
  for (int d = 0; d < 3; ++d) {
    const double extent = b.hi[d] - b.lo[d];
    g.n[d] = std::max(1L, std::lround(extent / dx));
    const double centre = 0.5 * (b.lo[d] + b.hi[d]);
    g.first[d] = centre - 0.5 * static_cast<double>(g.n[d] - 1) * dx;
  }
  g.volume = thickness > 0 ? dx * dx * thickness : dx * dx * dx;
  return g;
}

void fill_lattice_rows(const Shape& shape, const LatticeGrid& g, long row_begin, long row_end,
                       NodeCloud& cloud) {
  const double dx = g.dx, tol = 1e-9 * dx;
  for (long row = row_begin; row < row_end; ++row) {
    const long j = row % g.n[1], k = row / g.n[1];
    for (long i = 0; i < g.n[0]; ++i) {
      // first + i dx as one fused multiply-add (std::fma: the same bits with or without an FMA
      // unit, and whatever the compiler fuses elsewhere): a point meant to sit on a plane
      // (CENS's pre-crack at x = 0) falls on the same side in every build.
      const Vec3 p{std::fma(static_cast<double>(i), dx, g.first.x),
                   std::fma(static_cast<double>(j), dx, g.first.y),
                   std::fma(static_cast<double>(k), dx, g.first.z)};
      if (shape.contains(p, tol)) {
        cloud.position.push_back(p);
        cloud.volume.push_back(g.volume);
      }
    }
  }
}

NodeCloud fill_lattice(const Shape& shape, double dx, double thickness) {
  const LatticeGrid g = lattice_grid(shape, dx, thickness);
  NodeCloud cloud;
  fill_lattice_rows(shape, g, 0, g.rows(), cloud);
  return cloud;
}

namespace {
std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
}  // namespace

void apply_jitter(NodeCloud& cloud, double dx, double fraction, std::uint64_t seed, int dimension,
                  std::uint64_t first_node) {
  if (fraction <= 0) return;
  // The stream is counter-based: after m draws the state is seed + m * 0x9e3779b97f4a7c15
  // (mod 2^64), so node g's draws start there with m = g * dimension.
  std::uint64_t state =
      seed + first_node * static_cast<std::uint64_t>(dimension) * 0x9e3779b97f4a7c15ULL;
  for (Vec3& p : cloud.position)
    for (int d = 0; d < dimension; ++d) {
      const double u01 = static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
      p[d] += (2.0 * u01 - 1.0) * fraction * dx;
    }
}

namespace {
// One whitespace-separated token of a node-file line and its 1-based column.
struct Token {
  std::string_view text;
  int column;
};

std::vector<Token> tokens_of(std::string_view line) {
  std::vector<Token> out;
  std::size_t k = 0;
  while (k < line.size()) {
    while (k < line.size() && (line[k] == ' ' || line[k] == '\t' || line[k] == '\r')) ++k;
    if (k == line.size()) break;
    const std::size_t start = k;
    while (k < line.size() && line[k] != ' ' && line[k] != '\t' && line[k] != '\r') ++k;
    out.push_back({line.substr(start, k - start), static_cast<int>(start) + 1});
  }
  return out;
}

const char* const kColumns[] = {"x", "y", "z", "block", "volume"};

// Why a token is not what its column needs ("" when it is): the whole token must parse.
std::string parse_number(const Token& t, double& value) {
  const char* b = t.text.data();
  const char* e = b + t.text.size();
  const auto [end, ec] = std::from_chars(b, e, value);
  if (ec == std::errc::result_out_of_range) return "is out of the range of a double";
  if (ec != std::errc() || end != e) return "is not a number";
  if (!std::isfinite(value)) return "is not a finite number";
  return "";
}
std::string parse_block(const Token& t, long& value) {
  const char* b = t.text.data();
  const char* e = b + t.text.size();
  const auto [end, ec] = std::from_chars(b, e, value);
  if (ec == std::errc::result_out_of_range) return "is out of the range of a block number";
  if (ec != std::errc() || end != e) return "is not an integer (the block number)";
  return "";
}
}  // namespace

namespace {
// One line of a node file (its number lineno): the node it gives, appended to cloud when its
// block column is block_id (block_id < 0: any), or an InputError naming the file, the line and
// the column.
void parse_node_line(const std::string& path, std::int64_t lineno, std::string_view line,
                     long block_id, NodeCloud& cloud) {
  if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  const std::vector<Token> cols = tokens_of(line);
  if (cols.empty()) return;  // blank or comment
  auto fail = [&](int column, const std::string& message) {
    throw InputError(SourceLoc{path, lineno, column, ""}, message);
  };
  const std::string expected = "expected 5 columns 'x y z block volume'";
  double v[5] = {0, 0, 0, 0, 0};
  long blk = 0;
  // 'x y z volume' is a common format that lacks the block column.
  if (cols.size() == 4)
    fail(cols[3].column,
         fmt::format("4 columns, {}: a file of 'x y z volume' needs a block column (e.g. 1) "
                     "before the volume",
                     expected));
  // Every column present is checked, in order, before the count: a header without '#' or a
  // bad number is named as such.
  for (std::size_t c = 0; c < std::min<std::size_t>(cols.size(), 5); ++c) {
    const std::string why = c == 3 ? parse_block(cols[c], blk) : parse_number(cols[c], v[c]);
    if (!why.empty())
      fail(cols[c].column, fmt::format("column {} ({}): '{}' {} ({}{})", c + 1, kColumns[c],
                                       cols[c].text, why, expected,
                                       lineno == 1 && c == 0 && why == "is not a number"
                                           ? "; a header line must start with '#'"
                                           : ""));
  }
  if (cols.size() < 5)
    fail(cols.back().column, fmt::format("{} columns, {}", cols.size(), expected));
  if (cols.size() > 5)
    fail(cols[5].column, fmt::format("unexpected extra column '{}' ({})", cols[5].text, expected));
  const double vol = v[4];
  if (!(vol > 0)) fail(cols[4].column, fmt::format("node volume must be positive, got {}", vol));
  if (block_id >= 0 && blk != block_id) return;
  cloud.position.push_back({v[0], v[1], v[2]});
  cloud.volume.push_back(vol);
  cloud.line.push_back(lineno);
}

std::ifstream open_node_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(SourceLoc{path, 0, 0, ""}, "is a folder, not a node file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLoc{path, 0, 0, ""}, "cannot open node file");
  return in;
}
}  // namespace

void read_node_lines(std::istream& in, const std::string& path, std::int64_t first_line,
                     long block_id, NodeCloud& cloud) {
  std::string line;
  for (std::int64_t lineno = first_line; std::getline(in, line); ++lineno)
    parse_node_line(path, lineno, line, block_id, cloud);
}

NodeCloud read_node_file(const std::string& path, long block_id) {
  std::ifstream in = open_node_file(path);
  NodeCloud cloud;
  read_node_lines(in, path, 1, block_id, cloud);
  return cloud;
}

NodeFilePart read_node_file_part(const std::string& path, int part, int parts) {
  std::ifstream in = open_node_file(path);
  in.seekg(0, std::ios::end);
  const std::streamoff bytes = in.tellg();
  // A pipe or a terminal has no size to split: the caller reads it whole instead (region.cpp).
  if (!in || bytes < 0)
    throw InputError(SourceLoc{path, 0, 0, ""},
                     "cannot seek in the node file (not a regular file) to read it in parts");
  const auto size = static_cast<std::uint64_t>(bytes);
  const std::uint64_t begin = size * static_cast<std::uint64_t>(part) /
                              static_cast<std::uint64_t>(parts),
                      end = size * static_cast<std::uint64_t>(part + 1) /
                            static_cast<std::uint64_t>(parts);
  NodeFilePart out;
  // The first line that starts at or after begin: a line starts at 0 and after each '\n'.
  std::uint64_t first = begin;
  if (begin > 0) {
    in.seekg(static_cast<std::streamoff>(begin - 1));
    std::string skip;
    std::getline(in, skip);  // to the '\n' at or after begin - 1
    if (!in) return out;     // no '\n' there: the part holds no line's start
    first = begin + skip.size();
  }
  if (first >= end) return out;
  in.clear();
  in.seekg(static_cast<std::streamoff>(first));
  out.text.resize(end - first);
  in.read(out.text.data(), static_cast<std::streamsize>(end - first));
  out.text.resize(static_cast<std::size_t>(in.gcount()));
  // The line that starts before end runs on to its '\n'.
  if (!out.text.empty() && out.text.back() != '\n') {
    std::string rest;
    if (std::getline(in, rest)) {
      out.text += rest;
      if (!in.eof()) out.text += '\n';
    }
  }
  for (char c : out.text) out.lines += c == '\n' ? 1 : 0;
  if (!out.text.empty() && out.text.back() != '\n') ++out.lines;
  return out;
}

void parse_node_file_part(const std::string& path, const NodeFilePart& part,
                          std::int64_t first_line, long block_id, NodeCloud& cloud) {
  std::string_view text = part.text;
  std::int64_t lineno = first_line;
  while (!text.empty()) {
    const std::size_t eol = text.find('\n');
    parse_node_line(path, lineno++, text.substr(0, eol), block_id, cloud);
    text = eol == std::string_view::npos ? std::string_view{} : text.substr(eol + 1);
  }
}

}  // namespace peridot::geometry
