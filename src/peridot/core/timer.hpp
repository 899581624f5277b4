#pragma once
#include <chrono>
#include <cstddef>

namespace peridot {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void reset() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Peak resident set size of this process in bytes (VmHWM), 0 if unknown.
std::size_t peak_memory_bytes();
// Memory this process may use: the machine's physical memory, or less under an address-space
// limit (ulimit -v); 0 if unknown.
std::size_t physical_memory_bytes();

}  // namespace peridot
