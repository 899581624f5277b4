#pragma once
// `peridot import peridigm DECK -o deck.yaml`: a Peridigm input deck (YAML or Teuchos XML)
// written as an equivalent Peridot deck. What maps is mapped; any parameter that has no
// Peridot equivalent is an InputError naming the parameter's path in the deck and why: none
// is dropped. docs/coming-from-peridigm.md lists the keys side by side.
#include <string>
#include <vector>

namespace peridot::peridigm {

struct Imported {
  std::string yaml;                // the Peridot deck
  std::vector<std::string> notes;  // what the user should know (also comments in yaml)
};

// deck: the Peridigm deck (.xml: XML, else YAML). out: where the Peridot deck will be written;
// the paths it holds (meshes, node files) are made relative to out's folder.
Imported import_peridigm(const std::string& deck, const std::string& out);

}  // namespace peridot::peridigm
