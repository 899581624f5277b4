#include "peridot/post/cracks_events.hpp"

#include <vector>

namespace peridot::post::crack {

void find_branching_events(CrackHistory& h, double prune) {
  std::vector<Fork> before;
  for (const auto& fr : h.frames) {
    for (const auto& f : fr.forks) {
      bool seen = false;
      for (const auto& b : before)
        seen = seen || (b.seed == f.seed && norm(b.position - f.position) <= prune);
      for (const auto& e : h.events)
        seen = seen || (e.seed == f.seed && norm(e.position - f.position) <= prune);
      if (!seen) h.events.push_back({f.seed, fr.frame, fr.time, f.position});
    }
    before = fr.forks;
  }
}

}  // namespace peridot::post::crack
