#pragma once
// What a run says as it goes (run/simulation.cpp's reporter: stderr and log.txt), as the
// explicit and the quasi-static runs take it.
#include <functional>
#include <string>

namespace peridot {

struct RunMessages {
  std::function<void(const std::string&)> line;                      // stderr and the log
  std::function<void(const std::string&, bool milestone)> progress;  // progress line
  std::function<void(const std::string&)> log;  // the log only (a line, without its end)
};

}  // namespace peridot
