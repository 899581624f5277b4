#pragma once
// Tip tracking for the crack analysis (post/cracks.hpp): the same tip followed from frame to
// frame, and its speed along the path.
#include "peridot/post/cracks.hpp"

namespace peridot::post::crack {

// Tip tracks: greedy nearest matching to the previous frame's tips of the same seed, no
// further than the attach distance (a farther tip is another crack's).
// Sets Tip::track in every frame of h.
void track_tips(CrackHistory& h, double attach);

// Speeds: slope of length over time over fit_frames frames of the same track, centred.
// Sets Tip::speed in every frame of h (after track_tips).
void fit_tip_speeds(CrackHistory& h, int fit_frames);

}  // namespace peridot::post::crack
