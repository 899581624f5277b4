// `peridot post fragments OUT_DIR`: the fragment-size distribution of a step, its Grady-Kipp
// and Mott fits, and the Grady size; and their figure, drawn by python/peridot/plot_fragments.py
// (matplotlib): N(>m) with the two fits, and the cumulative number and mass fractions against
// the equivalent diameter with the Grady size as a line.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "peridot/core/error.hpp"
#include "peridot/output/record.hpp"
#include "peridot/post/fragments.hpp"
#include "post_commands.hpp"

namespace peridot::cli {

void add_post_fragments(CLI::App& post, std::function<int()>& action) {
  struct Args {
    std::string out_dir, output, png;
    bool no_png = false;
    post::FragmentPostOptions opt;
  };
  auto a = std::make_shared<Args>();
  auto* c = post.add_subcommand(
      "fragments", "Fragment-size distribution of a step, its Grady-Kipp and Mott fits");
  c->add_option("out_dir", a->out_dir, "Output folder of `peridot run` (with output.fragments)")
      ->required();
  c->add_option("--step", a->opt.step, "Step of the fragment table (the last)");
  c->add_option("--min-nodes", a->opt.min_nodes,
                "Fragments with fewer nodes are not counted (1: all)")
      ->check(CLI::PositiveNumber);
  c->add_option("--dimension", a->opt.dimension, "2 or 3: Mott's exponent (run.json's, else 3)")
      ->check(CLI::IsMember({2, 3}));
  c->add_option("--grady-size", a->opt.grady_size, "Grady size s in m, to compare with")
      ->check(CLI::PositiveNumber);
  c->add_option("--strain-rate", a->opt.strain_rate,
                "Strain rate (1/s): with --fracture-energy, s = (24 G0/(rho edot^2))^(1/3)")
      ->check(CLI::PositiveNumber);
  c->add_option("--fracture-energy", a->opt.fracture_energy, "G0 in J/m^2, for the Grady size")
      ->check(CLI::PositiveNumber);
  c->add_option("--density", a->opt.density,
                "Density for the Grady size (the fragments' mass over their volume)")
      ->check(CLI::PositiveNumber);
  c->add_option("--block", a->opt.block,
                "Only the fragments of this block's nodes (run.json's blocks), e.g. a projectile");
  c->add_option("-o,--output", a->output, "Folder for the CSV and JSON (OUT_DIR/fragment_stats)");
  c->add_option("--png", a->png, "The figure (that folder's fragments_step_N.png)");
  c->add_flag("--no-png", a->no_png, "Do not draw the figure (it needs Python 3 with matplotlib)");
  c->callback([a, &action] {
    action = [a] {
      if ((a->opt.strain_rate > 0) != (a->opt.fracture_energy > 0) && a->opt.grady_size <= 0)
        throw InputError(
            "--strain-rate and --fracture-energy go together: the Grady size needs both");
      const std::filesystem::path out = a->out_dir;
      if (std::filesystem::exists(out / output::kRecordFile)) output::start_recording(out, true);
      const post::FragmentPost p = post::analyze_fragments(out, a->opt);
      const std::filesystem::path stats =
          a->output.empty() ? out / "fragment_stats" : std::filesystem::path(a->output);
      const auto files = post::write_fragment_post(p, stats);
      fmt::print("step {}{}: {} fragments, {} with at least {} node{}\n", p.step,
                 std::isfinite(p.time) ? fmt::format(" (t = {:.6g} s)", p.time) : "", p.fragments,
                 p.counted, p.min_nodes, p.min_nodes == 1 ? "" : "s");
      if (!p.block.empty()) fmt::print("block {} only\n", p.block);
      fmt::print("mass: {:.6g} kg in fragments, {:.6g} kg counted, {:.6g} kg the largest{}\n",
                 p.fragment_mass, p.counted_mass, p.largest_mass,
                 std::isfinite(p.dust_mass) ? fmt::format(", {:.6g} kg dust", p.dust_mass) : "");
      if (std::isfinite(p.largest_velocity[0]))
        fmt::print("the largest: velocity ({:.6g}, {:.6g}, {:.6g}) m/s\n", p.largest_velocity[0],
                   p.largest_velocity[1], p.largest_velocity[2]);
      if (p.counted == 0) {
        fmt::print("no fragment counted: no fits\n");
      } else {
        fmt::print("equivalent diameter: mean {:.6g} m, median {:.6g} m, mass-weighted {:.6g} m\n",
                   p.mean_diameter, p.median_diameter, p.mass_weighted_diameter);
        fmt::print("Grady-Kipp N(>m) = {} exp(-m/mu): mu = {:.6g} kg, KS distance {:.3f}\n",
                   p.counted, p.grady_kipp.mu, p.grady_kipp.ks);
        fmt::print("Mott N(>m) = {} exp(-(m/mu)^(1/{})): mu = {:.6g} kg, KS distance {:.3f}\n",
                   p.counted, p.dimension, p.mott.mu, p.mott.ks);
        fmt::print("KS distance that rejects a form at 5%: about {:.3f}\n",
                   1.36 / std::sqrt(static_cast<double>(p.counted)));
      }
      if (p.grady_size > 0)
        fmt::print("Grady size {:.6g} m: mean diameter / Grady size = {:.3f}\n", p.grady_size,
                   p.mean_diameter / p.grady_size);
      for (const auto& f : files) fmt::print("wrote {}\n", f.string());
      if (a->no_png) return 0;
      if (p.counted == 0) {
        fmt::print("no figure: no fragment counted\n");
        return 0;
      }
      const std::string png =
          a->png.empty() ? (stats / fmt::format("fragments_step_{:08d}.png", p.step)).string()
                         : a->png;
      const int status = run_drawing(
          "plot_fragments.py",
          {out.string(), "--stats", stats.string(), "--step", std::to_string(p.step), "-o", png});
      if (status != 0)
        throw std::runtime_error(fmt::format(
            "the statistics are written to {}, but drawing {} failed (plot_fragments.py exit "
            "status {}); --no-png skips the figure",
            stats.string(), png, status));
      return 0;
    };
  });
}

}  // namespace peridot::cli
