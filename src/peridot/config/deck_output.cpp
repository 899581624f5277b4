// The deck's output section: frames, history, fragments, checkpoints.
#include <fmt/format.h>

#include <cmath>

#include "peridot/config/deck_sections.hpp"
#include "peridot/config/exodus_keys.hpp"

namespace peridot::config::deck {

void read_output(const MapReader& top, Config& c) {
  Output& o = c.output;
  const bool qs = c.solver.type == "quasi_static";  // per load step: every step, every 10th
  if (qs) {
    o.fields_every = 10;
    o.history_every = 1;
  }
  o.fields_loc = top.loc("output");
  if (top.has("output")) {
    MapReader r =
        top.map("output", {"directory", "format", "fields", "history", "checkpoint", "fragments"});
    o.fields_loc = r.loc("fields");
    o.directory = r.string("directory", "out");
    if (o.directory.empty()) r.fail("directory", "expected a folder name, got an empty string");
    read_output_format(r, o);
    if (r.has("fields")) {
      MapReader f = r.map("fields", {"every"});
      o.fields_every = f.integer("every", qs ? 10 : 100, 1);
      o.fields_loc = f.loc("every");
    }
    if (r.has("history")) {
      MapReader h = r.map("history", {"every"});
      o.history_every = h.integer("every", qs ? 1 : 10, 1);
    }
    if (r.has("fragments")) {
      MapReader fr = r.map("fragments", {"every", "max_damage"});
      o.fragments_every = fr.integer("every", o.fields_every, 1);
      o.fragments_max_damage = fr.number("max_damage", 0.5);
      if (!(o.fragments_max_damage > 0 && o.fragments_max_damage <= 1))
        fr.fail("max_damage", fmt::format("expected a damage in (0, 1] (nodes at or above it "
                                          "are dust), got {}",
                                          o.fragments_max_damage));
      o.fragments_loc = r.loc("fragments");
    }
    if (r.has("checkpoint")) {
      MapReader k = r.map("checkpoint", {"every", "wall_minutes", "keep"});
      o.checkpoint_every = k.integer("every", 0, 0);
      o.checkpoint_wall_minutes = k.number("wall_minutes", 0.0);
      if (!(o.checkpoint_wall_minutes >= 0) || !std::isfinite(o.checkpoint_wall_minutes))
        k.fail("wall_minutes", fmt::format("expected minutes >= 0 (0: not by wall time), got {}",
                                           o.checkpoint_wall_minutes));
      o.checkpoint_keep = k.integer("keep", 2, 1);
      if (!o.checkpoints())
        k.fail("every", "a checkpoint section needs every (steps) or wall_minutes above 0");
    }
  }
  YAML::Node rec(YAML::NodeType::Map);
  rec["directory"] = o.directory;
  if (o.exodus || !o.vtu) rec["format"] = output_format_record(o);
  rec["fields"]["every"] = o.fields_every;
  rec["history"]["every"] = o.history_every;
  if (o.fragments_every > 0) {
    rec["fragments"]["every"] = o.fragments_every;
    rec["fragments"]["max_damage"] = o.fragments_max_damage;
  }
  if (o.checkpoints()) {
    rec["checkpoint"]["every"] = o.checkpoint_every;
    rec["checkpoint"]["wall_minutes"] = o.checkpoint_wall_minutes;
    rec["checkpoint"]["keep"] = o.checkpoint_keep;
  }
  top.record("output", rec);
}

}  // namespace peridot::config::deck
