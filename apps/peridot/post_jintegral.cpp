// `peridot post jintegral OUT_DIR --tip X,Y --radius R[,R2...]`: J around a crack tip of a run's
// frame (2D, or a 3D plate's through-thickness average), by the domain integral on the
// correspondence gradient (post/jintegral.hpp).
#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "peridot/core/error.hpp"
#include "peridot/output/file.hpp"
#include "peridot/output/record.hpp"
#include "peridot/post/jintegral.hpp"
#include "post_commands.hpp"

namespace peridot::cli {

void add_post_jintegral(CLI::App& post, std::function<int()>& action) {
  struct Args {
    std::string out_dir, tip, radius, direction = "1,0", plane;
    double youngs = 0, poisson = -2;
    post::JOptions opt;
  };
  auto a = std::make_shared<Args>();
  auto* c = post.add_subcommand(
      "jintegral", "J-integral around a crack tip (2D; 3D: the through-thickness average)");
  c->add_option("out_dir", a->out_dir, "Output folder of `peridot run`")->required();
  c->add_option("--tip", a->tip, "Crack tip X,Y in m (reference position)")->required();
  c->add_option("--radius", a->radius,
                "Outer radius of the annulus in m; several, comma-separated, give one J each")
      ->required();
  c->add_option("--inner", a->opt.inner, "Inner radius in m (radius/2; at least 2 horizons)");
  c->add_option("--direction", a->direction, "Crack direction of growth X,Y (1,0)");
  c->add_option("--gradient-radius", a->opt.gradient_radius,
                "Neighbourhood of the displacement gradient in m (the horizon)");
  c->add_option("--open-stretch", a->opt.open_stretch,
                "Pairs stretched beyond this straddle an open crack (the critical stretch)");
  c->add_flag(
      "--linear-q", [a](std::int64_t) { a->opt.smooth_q = false; },
      "Weight q linear in r across the annulus (default: smooth, 1 - 3t^2 + 2t^3)");
  c->add_option("--frame", a->opt.frame, "Frame index, negative from the end (-1: the last)");
  c->add_option("--youngs", a->youngs, "Young's modulus in Pa (the material's)");
  c->add_option("--poisson", a->poisson, "Poisson's ratio (the material's)");
  c->add_option("--plane", a->plane, "stress or strain (the deck's)")
      ->check(CLI::IsMember({"stress", "strain"}));
  c->callback([a, &action] {
    action = [a] {
      const auto tip = parse_numbers("--tip", a->tip),
                 dir = parse_numbers("--direction", a->direction);
      if (tip.size() != 2) throw InputError(fmt::format("--tip '{}': expected X,Y", a->tip));
      if (dir.size() != 2)
        throw InputError(fmt::format("--direction '{}': expected X,Y", a->direction));
      post::JOptions opt = a->opt;
      opt.tip = {tip[0], tip[1], 0};
      opt.direction = {dir[0], dir[1], 0};
      if (a->youngs > 0) opt.youngs = a->youngs;
      if (a->poisson > -1) opt.poisson = a->poisson;
      if (!a->plane.empty()) opt.plane_strain = a->plane == "strain";
      if (std::filesystem::exists(std::filesystem::path(a->out_dir) / output::kRecordFile))
        output::start_recording(a->out_dir, true);
      nlohmann::ordered_json j;
      j["tip"] = tip;
      j["direction"] = dir;
      j["domains"] = nlohmann::ordered_json::array();
      bool first = true;
      for (double r : parse_numbers("--radius", a->radius)) {
        opt.radius = r;
        const auto res = post::jintegral_of_run(a->out_dir, opt);
        if (first) {
          fmt::print(
              "frame {} at t = {:.6g} s; E = {:.4g} Pa, nu = {:.4g}, plane {}, E' = {:.4g} Pa; "
              "horizon {:.4g} m\n",
              res.frame, res.time, res.material.youngs, res.material.poisson,
              res.material.plane_strain ? "strain" : "stress", res.e_prime, res.horizon);
          j["frame"] = res.frame;
          j["time"] = res.time;
          j["youngs_modulus"] = res.material.youngs;
          j["poissons_ratio"] = res.material.poisson;
          j["plane"] = res.material.plane_strain ? "strain" : "stress";
          j["e_prime"] = res.e_prime;
          first = false;
        }
        fmt::print(
            "annulus {:.4g} < r < {:.4g} m ({} nodes, {} without a gradient, {} pairs cut): "
            "J = {:.6g} J/m^2, K = {:.6g} Pa m^0.5\n",
            res.inner, res.outer, res.nodes, res.singular, res.cut_pairs, res.j, res.k);
        j["domains"].push_back({{"inner", res.inner},
                                {"outer", res.outer},
                                {"nodes", res.nodes},
                                {"J", res.j},
                                {"K", res.k}});
      }
      output::write_atomically(std::filesystem::path(a->out_dir) / "jintegral.json",
                               j.dump(2) + "\n");
      return 0;
    };
  });
}

}  // namespace peridot::cli
