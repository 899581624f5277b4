// `peridot post compare RUN_A RUN_B`: do two runs give the same fields and histories?
#include <fmt/format.h>

#include <memory>

#include "peridot/post/compare.hpp"
#include "post_commands.hpp"

namespace peridot::cli {

void add_post_compare(CLI::App& post, std::function<int()>& action) {
  struct Args {
    std::string a, b;
    post::CompareOptions opt;
  };
  auto args = std::make_shared<Args>();
  auto* c = post.add_subcommand(
      "compare",
      "Compare two runs' frames (nodes matched by id) and histories: exit 0 when they agree "
      "within the tolerance, 1 when they differ");
  c->add_option("run_a", args->a, "Output folder of `peridot run` (A)")->required();
  c->add_option("run_b", args->b, "Output folder of `peridot run` (B)")->required();
  c->add_option("--tolerance", args->opt.tolerance,
                "Largest |a-b| accepted (0: identical bits; NaN equals NaN)")
      ->check(CLI::NonNegativeNumber);
  c->callback([args, &action] {
    action = [args] {
      const auto r = post::compare_runs(args->a, args->b, args->opt);
      for (const auto& line : r.differences) fmt::print("{}\n", line);
      const std::string what =
          fmt::format("{} frames ({} nodes, {} arrays), {} history rows ({} columns)", r.frames,
                      r.nodes, r.arrays, r.history_rows, r.history_columns);
      if (!r.equal()) {
        fmt::print("A ({}) and B ({}) differ: {} difference{}; compared {}\n", args->a, args->b,
                   r.differences.size(), r.differences.size() == 1 ? "" : "s", what);
        return 1;
      }
      fmt::print("A ({}) and B ({}) are {}: {}\n", args->a, args->b,
                 args->opt.tolerance > 0 ? fmt::format("equal within {:g}", args->opt.tolerance)
                                         : std::string("identical"),
                 what);
      return 0;
    };
  });
}

}  // namespace peridot::cli
