// `peridot import peridigm DECK -o deck.yaml`: a Peridigm deck (YAML or XML) as a Peridot deck.
#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <memory>

#include "peridot/import/peridigm.hpp"
#include "post_commands.hpp"

namespace peridot::cli {

void add_import(CLI::App& app, std::function<int()>& action) {
  auto* imp = app.add_subcommand("import", "Write another code's input deck as a Peridot deck");
  imp->require_subcommand(1);
  struct Args {
    std::string deck, out;
  };
  auto args = std::make_shared<Args>();
  auto* p = imp->add_subcommand(
      "peridigm",
      "A Peridigm deck (YAML, or Teuchos XML for .xml) as a Peridot deck; a parameter that "
      "does not map is an error (exit 2) naming it (docs/coming-from-peridigm.md)");
  p->add_option("deck", args->deck, "The Peridigm deck")->required();
  p->add_option("-o,--output", args->out, "The Peridot deck to write (YAML)")->required();
  p->callback([args, &action] {
    action = [args] {
      const auto r = peridigm::import_peridigm(args->deck, args->out);
      {
        std::ofstream out(args->out + ".tmp", std::ios::binary);
        out << r.yaml;
        out.close();
        if (!out) throw std::runtime_error("writing '" + args->out + "' failed");
      }
      if (std::rename((args->out + ".tmp").c_str(), args->out.c_str()) != 0)
        throw std::runtime_error("writing '" + args->out + "' failed");
      for (const auto& n : r.notes) fmt::print(stderr, "note: {}\n", n);
      fmt::print("wrote {} (from {})\n", args->out, args->deck);
      return 0;
    };
  });
}

}  // namespace peridot::cli
