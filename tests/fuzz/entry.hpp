#pragma once
// The fuzzed entry points: each feeds one input, as bytes, through the real reader that
// `peridot check` or `peridot post` uses. A peridot input error (InputError, or the
// std::invalid_argument an expression that does not parse throws) is a normal outcome and is
// caught here; anything else escapes: another exception, a crash, a sanitizer report. The
// libFuzzer harnesses (fuzz_*.cpp) call them, and so does the gtest that replays the inputs
// fuzzing found (tests/regression/test_fuzz_found.cpp).
#include <string_view>

namespace peridot::fuzz {

// A YAML deck: parsed and checked as `peridot check` does (every key, the materials' included)
// and refused by the limits checked before any node is generated (problem/limits.hpp), but no
// lattice is built: a deck asking for 1e12 nodes costs nothing here.
void deck(std::string_view data);

// A node file, read for a fixed deck's node-file block and checked as the model's builder
// checks it once read (volumes, memory, the neighbour grid's extent).
void node_file(std::string_view data);

// An expression of x, y, z, t: parsed, copied and evaluated at a few points, checked for a
// finite value as a condition is.
void expression(std::string_view data);

// A .vtu frame, or a .pvtu index, a NUL byte and the .vtu its pieces may name as 'piece.vtu'
// (an input whose text before its first NUL byte has no <AppendedData> tag). Read as `peridot
// post` reads them, with every array converted to doubles and, where integer, to integers.
void frames(std::string_view data);

}  // namespace peridot::fuzz
