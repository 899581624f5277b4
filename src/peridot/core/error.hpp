#pragma once
// Errors. InputError is a problem with what the user gave (deck, node file, command line):
// it names the file, line and key and stops the program with exit status 2 before any
// computation. Anything else that escapes is a runtime failure (exit status 1).
#include <cstdint>
#include <stdexcept>
#include <string>

namespace peridot {

// Where in an input file a value came from. line and column are 1-based; 0 means unknown.
// The line is 64-bit: a node file can hold more than 2^31 lines.
struct SourceLoc {
  std::string file;
  std::int64_t line = 0;
  int column = 0;
  std::string key;  // dotted path of the key, e.g. "materials.steel.density"
};

class InputError : public std::runtime_error {
 public:
  InputError(const SourceLoc& loc, const std::string& message);
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// A failure of the run that every rank meets together (decided by a collective: a run that
// diverged, an output one rank could not write, shared by par::agree). Each rank returns exit
// status 1 and rank 0 alone reports it, with no abort. status_written: the run has written
// its run.json already (a diverged run's), else the run writes one with "status": "failed".
class RunFailure : public std::runtime_error {
 public:
  explicit RunFailure(const std::string& message, bool status_written = false)
      : std::runtime_error(message), status_written_(status_written) {}
  bool status_written() const { return status_written_; }

 private:
  bool status_written_;
};

std::string format_location(const SourceLoc& loc);
// "FILE:LINE:COL: warning: 'KEY': message", the form of an error's message.
std::string format_warning(const SourceLoc& loc, const std::string& message);

}  // namespace peridot
