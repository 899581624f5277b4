#pragma once
// Branching events for the crack analysis (post/cracks.hpp): where and when a crack forked.
#include "peridot/post/cracks.hpp"

namespace peridot::post::crack {

// Branching events: forks with no fork of the same seed near them in the previous frame.
// A fork within prune of an earlier event of its seed is that event. Appends to h.events.
void find_branching_events(CrackHistory& h, double prune);

}  // namespace peridot::post::crack
