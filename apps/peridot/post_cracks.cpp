// `peridot post cracks OUT_DIR`: crack paths, tips, speeds and branches from the damage field.
#include <fmt/format.h>

#include <memory>

#include "peridot/core/error.hpp"
#include "peridot/output/record.hpp"
#include "peridot/post/cracks.hpp"
#include "post_commands.hpp"

namespace peridot::cli {

namespace {

Vec3 parse_vec3(const std::string& s, const char* option) {
  const std::vector<double> v = parse_numbers(option, s, "expected x,y,z or x,y");
  if (v.size() != 2 && v.size() != 3)
    throw InputError(fmt::format("{} '{}': expected x,y,z or x,y", option, s));
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

}  // namespace

void add_post_cracks(CLI::App& post, std::function<int()>& action) {
  struct Args {
    std::string out_dir, csv_dir, frames = "all", direction = "1,0,0", plane;
    std::vector<std::string> seeds;
    post::CrackOptions opt;
    bool keep_initial = false, no_nucleation = false;
  };
  auto a = std::make_shared<Args>();
  auto* c = post.add_subcommand(
      "cracks",
      "Crack paths, tips, tip speeds, branch angles and branching events from the damage");
  c->add_option("out_dir", a->out_dir, "Output folder of `peridot run` (holds fields.pvd)")
      ->required();
  c->add_option("--threshold", a->opt.threshold, "Damage at which a node counts as cracked (0.35)");
  c->add_option("--direction", a->direction,
                "Angles are measured to this direction: x,y,z (1,0,0)");
  c->add_option("--seed", a->seeds,
                "Crack start x,y,z (repeatable); default: the pre-cracks' tips (run.json)")
      ->allow_extra_args(false);
  c->add_option("--frames", a->frames, "Frames: all, last, or indices/ranges: 0,4,10-20 (all)");
  c->add_option("-o,--output", a->csv_dir, "Folder for the CSV files (OUT_DIR/cracks)");
  c->add_option("--plane", a->plane, "Analysis plane of a 3D model: xy, yz or xz (the thin one)");
  c->add_option("--spacing", a->opt.spacing,
                "Grid cell (default: the blocks' smallest spacing, run.json)");
  c->add_option("--horizon", a->opt.horizon, "Horizon (default: the blocks' largest, run.json)");
  c->add_option("--prune", a->opt.prune,
                "Shortest side branch kept (default: 2 band half-widths + 2 cells)");
  c->add_option("--attach", a->opt.attach, "Largest seed-to-crack distance (2 horizons + 2 cells)");
  c->add_option("--simplify", a->opt.simplify, "Polyline tolerance (2 cells)");
  c->add_option(
      "--zone", a->opt.zone,
      "Band parts holding a disc of this radius are damage zones, not cracks (2 horizons; "
      "negative: keep)");
  c->add_option("--initial-length", a->opt.initial_length,
                "A branch's initial angle is fitted over this length from its start (5 horizons)");
  c->add_option("--fit-frames", a->opt.fit_frames, "Frames in each tip-speed fit (5)");
  c->add_flag("--keep-initial", a->keep_initial, "Keep the first frame's damage (the pre-cracks')");
  c->add_flag("--no-nucleation", a->no_nucleation, "Only cracks that reach a seed");
  c->callback([a, &action] {
    action = [a] {
      post::CrackOptions opt = a->opt;
      opt.direction = parse_vec3(a->direction, "--direction");
      for (const auto& s : a->seeds) opt.seeds.push_back(parse_vec3(s, "--seed"));
      opt.exclude_initial = !a->keep_initial;
      opt.nucleation = !a->no_nucleation;
      if (!a->plane.empty()) {
        if (a->plane == "yz")
          opt.plane_normal = 0;
        else if (a->plane == "xz")
          opt.plane_normal = 1;
        else if (a->plane == "xy")
          opt.plane_normal = 2;
        else
          throw InputError(fmt::format("--plane '{}': expected xy, yz or xz", a->plane));
      }
      // The CSV files join the run's record (output/record.hpp) when they go into its folder, so
      // that the next run into the folder removes them.
      if (std::filesystem::exists(std::filesystem::path(a->out_dir) / output::kRecordFile))
        output::start_recording(a->out_dir, true);
      const auto h = post::analyze_output(a->out_dir, opt, a->frames);
      const std::filesystem::path dir = a->csv_dir.empty()
                                            ? std::filesystem::path(a->out_dir) / "cracks"
                                            : std::filesystem::path(a->csv_dir);
      post::write_crack_csv(h, dir);
      // Summary: the seeds, and the last frame's branches and tips.
      fmt::print(
          "grid {:.4g}, horizon {:.4g}, prune {:.4g}, attach {:.4g}, zone {:.4g}; {} frames, {} "
          "seeds\n",
          h.spacing, h.horizon, h.prune, h.attach, h.zone, h.frames.size(), h.seeds.size());
      for (std::size_t s = 0; s < h.seeds.size(); ++s)
        fmt::print("seed {} ({}): ({:.6g}, {:.6g}, {:.6g})\n", s, h.seed_origin[s], h.seeds[s].x,
                   h.seeds[s].y, h.seeds[s].z);
      if (!h.frames.empty()) {
        const auto& fr = h.frames.back();
        fmt::print("frame {} (t = {:.6g}):\n", fr.frame, fr.time);
        for (const auto& b : fr.branches)
          fmt::print(
              "  seed {} branch {} (from {}): length {:.4g}, angle {:.1f}° (signed {:.1f}°), "
              "initial {:.1f}°\n",
              b.seed, b.id, b.parent, b.length, b.angle_deg, b.signed_angle_deg,
              b.initial_angle_deg);
        for (const auto& t : fr.tips)
          fmt::print("  seed {} tip {}: ({:.6g}, {:.6g}, {:.6g}), length {:.4g}, speed {:.4g}\n",
                     t.seed, t.track, t.position.x, t.position.y, t.position.z, t.length, t.speed);
      }
      fmt::print("{} branching events; CSV in {}\n", h.events.size(), dir.string());
      return 0;
    };
  });
}

}  // namespace peridot::cli
