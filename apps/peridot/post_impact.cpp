// `peridot post impact OUT_DIR`: exit velocity, radial cracks and hole radii of an impact.
#include <fmt/format.h>

#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "peridot/core/error.hpp"
#include "peridot/output/record.hpp"
#include "peridot/output/vtu.hpp"
#include "peridot/post/impact.hpp"
#include "post_commands.hpp"

namespace peridot::cli {

void add_post_impact(CLI::App& post, std::function<int()>& action) {
  struct Args {
    std::string out_dir, axis = "0,0,1";
    post::ImpactOptions opt;
  };
  auto a = std::make_shared<Args>();
  auto* c = post.add_subcommand(
      "impact", "Projectile exit velocity; radial cracks and hole radius on the target's faces");
  c->add_option("out_dir", a->out_dir, "Output folder of `peridot run`")->required();
  c->add_option("--projectile", a->opt.projectile, "Projectile block (rod)");
  c->add_option("--target", a->opt.target, "Target block (tile)");
  c->add_option("--axis", a->axis, "Impact axis x,y,z, through the projectile's start (0,0,1)");
  c->add_option("--threshold", a->opt.threshold, "Damage marking cracks and the hole (0.4)");
  c->add_option("--circle", a->opt.circle,
                "Radius of the crack-count circle in m (1.5 x hole radius + 4 spacings)");
  c->add_option("--frame", a->opt.frame, "Frame index (the last)");
  c->add_flag("--faces", a->opt.write_faces,
              "Also write the faces' damage: OUT_DIR/impact_front.csv, impact_back.csv");
  c->callback([a, &action] {
    action = [a] {
      const std::vector<double> v = parse_numbers("--axis", a->axis);
      if (v.size() != 3) throw InputError(fmt::format("--axis '{}': expected x,y,z", a->axis));
      post::ImpactOptions opt = a->opt;
      opt.axis = {v[0], v[1], v[2]};
      // What post writes into a run's folder joins the run's record (output/record.hpp), so that
      // the next run into the folder removes it.
      if (std::filesystem::exists(std::filesystem::path(a->out_dir) / output::kRecordFile))
        output::start_recording(a->out_dir, true);
      const auto m = post::measure_impact(a->out_dir, opt);
      fmt::print("frame at t = {:.6g} s; target spacing {:.4g} m\n", m.time, m.spacing);
      fmt::print("projectile '{}': initial {:.1f} m/s, exit {:.1f} m/s\n", opt.projectile,
                 m.initial_velocity, m.exit_velocity);
      for (auto [name, f] : {std::pair{"front", &m.front}, std::pair{"back", &m.back}})
        fmt::print(
            "{} face ({} nodes): {} radial cracks (circle r = {:.4g} m), hole radius {:.4g} m\n",
            name, f->nodes, f->radial_cracks, f->circle, f->hole_radius);
      nlohmann::ordered_json j;
      j["time"] = m.time;
      j["initial_velocity"] = m.initial_velocity;
      j["exit_velocity"] = m.exit_velocity;
      for (auto [name, f] : {std::pair{"front", &m.front}, std::pair{"back", &m.back}})
        j[name] = {{"radial_cracks", f->radial_cracks},
                   {"hole_radius", f->hole_radius},
                   {"circle", f->circle},
                   {"nodes", f->nodes}};
      output::write_atomically(std::filesystem::path(a->out_dir) / "impact.json", j.dump(2) + "\n");
      return 0;
    };
  });
}

}  // namespace peridot::cli
