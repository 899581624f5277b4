#include "peridot/geometry/lattice.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "peridot/core/error.hpp"

namespace peridot::geometry {

NodeCloud fill_lattice(const Shape& shape, double dx, double thickness) {
  const Aabb b = shape.bounds();
  long n[3];
  Vec3 first;
  for (int d = 0; d < 3; ++d) {
    const double extent = b.hi[d] - b.lo[d];
    n[d] = std::max(1L, std::lround(extent / dx));
    const double centre = 0.5 * (b.lo[d] + b.hi[d]);
    first[d] = centre - 0.5 * static_cast<double>(n[d] - 1) * dx;
  }
  NodeCloud cloud;
  const double tol = 1e-9 * dx;
  const double vol = thickness > 0 ? dx * dx * thickness : dx * dx * dx;
  for (long k = 0; k < n[2]; ++k)
    for (long j = 0; j < n[1]; ++j)
      for (long i = 0; i < n[0]; ++i) {
        const Vec3 p{first.x + static_cast<double>(i) * dx, first.y + static_cast<double>(j) * dx,
                     first.z + static_cast<double>(k) * dx};
        if (shape.contains(p, tol)) {
          cloud.position.push_back(p);
          cloud.volume.push_back(vol);
        }
      }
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

void apply_jitter(NodeCloud& cloud, double dx, double fraction, std::uint64_t seed, int dimension) {
  if (fraction <= 0) return;
  std::uint64_t state = seed;
  for (Vec3& p : cloud.position)
    for (int d = 0; d < dimension; ++d) {
      const double u01 = static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
      p[d] += (2.0 * u01 - 1.0) * fraction * dx;
    }
}

NodeCloud read_node_file(const std::string& path, long block_id) {
  std::ifstream in(path);
  if (!in) throw InputError(SourceLoc{path, 0, 0, ""}, "cannot open node file");
  NodeCloud cloud;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream ss(line);
    double x, y, z, vol;
    long blk;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank or comment
    if (!(ss >> x >> y >> z >> blk >> vol))
      throw InputError(SourceLoc{path, lineno, 0, ""}, "expected 5 columns 'x y z block volume'");
    std::string extra;
    if (ss >> extra)
      throw InputError(SourceLoc{path, lineno, 0, ""},
                       fmt::format("unexpected extra column '{}'", extra));
    if (!(vol > 0) || !std::isfinite(vol))
      throw InputError(SourceLoc{path, lineno, 0, ""},
                       fmt::format("node volume must be positive, got {}", vol));
    if (block_id >= 0 && blk != block_id) continue;
    cloud.position.push_back({x, y, z});
    cloud.volume.push_back(vol);
  }
  return cloud;
}

}  // namespace peridot::geometry
