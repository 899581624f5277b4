// The crack analysis's CSV files (post/cracks.hpp, write_crack_csv): one row per path point,
// branch, segment, tip, branching event and seed.
#include <fmt/format.h>

#include <stdexcept>
#include <string>

#include "peridot/output/file.hpp"
#include "peridot/post/cracks.hpp"

namespace peridot::post {

namespace fs = std::filesystem;

void write_crack_csv(const CrackHistory& h, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(fmt::format("cannot create '{}': {}", dir.string(), ec.message()));
  auto p3 = [](Vec3 p) { return fmt::format("{:.9g},{:.9g},{:.9g}", p.x, p.y, p.z); };
  std::string paths = "frame,time,seed,branch,parent,point,x,y,z\n";
  std::string branches =
      "frame,time,seed,branch,parent,x0,y0,z0,x1,y1,z1,length,angle_deg,signed_angle_deg,"
      "chord_angle_deg,tip,initial_angle_deg,initial_signed_angle_deg\n";
  std::string segments =
      "frame,time,seed,branch,segment,x0,y0,z0,x1,y1,z1,length,angle_deg,signed_angle_deg\n";
  std::string tips = "frame,time,seed,track,x,y,z,length,speed\n";
  std::string events = "frame,time,seed,x,y,z\n";
  std::string seeds = "seed,origin,x,y,z\n";
  for (std::size_t q = 0; q < h.seeds.size(); ++q)
    seeds += fmt::format("{},{},{}\n", q, h.seed_origin[q], p3(h.seeds[q]));
  for (const auto& fr : h.frames) {
    for (const auto& b : fr.branches) {
      for (std::size_t q = 0; q < b.points.size(); ++q)
        paths += fmt::format("{},{:.9g},{},{},{},{},{}\n", fr.frame, fr.time, b.seed, b.id,
                             b.parent, q, p3(b.points[q]));
      branches += fmt::format(
          "{},{:.9g},{},{},{},{},{},{:.9g},{:.6f},{:.6f},{:.6f},{},{:.6f},{:.6f}\n", fr.frame,
          fr.time, b.seed, b.id, b.parent, p3(b.points.front()), p3(b.points.back()), b.length,
          b.angle_deg, b.signed_angle_deg, b.chord_angle_deg, b.tip ? 1 : 0, b.initial_angle_deg,
          b.initial_signed_angle_deg);
      for (std::size_t q = 0; q < b.segments.size(); ++q) {
        const auto& s = b.segments[q];
        segments += fmt::format("{},{:.9g},{},{},{},{},{},{:.9g},{:.6f},{:.6f}\n", fr.frame,
                                fr.time, b.seed, b.id, q, p3(s.a), p3(s.b), s.length, s.angle_deg,
                                s.signed_angle_deg);
      }
    }
    for (const auto& t : fr.tips)
      tips += fmt::format("{},{:.9g},{},{},{},{:.9g},{:.9g}\n", fr.frame, fr.time, t.seed, t.track,
                          p3(t.position), t.length, t.speed);
  }
  for (const auto& e : h.events)
    events += fmt::format("{},{:.9g},{},{}\n", e.frame, e.time, e.seed, p3(e.position));
  output::write_atomically(dir / "paths.csv", paths);
  output::write_atomically(dir / "branches.csv", branches);
  output::write_atomically(dir / "segments.csv", segments);
  output::write_atomically(dir / "tips.csv", tips);
  output::write_atomically(dir / "branching.csv", events);
  output::write_atomically(dir / "seeds.csv", seeds);
}

}  // namespace peridot::post
