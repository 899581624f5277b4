#pragma once
// A scalar expression of x, y, z (reference coordinates) and t, parsed by muParser, with
// muParser's functions and friedlander(t, p_s, t_d, b) = p_s (1 - t/t_d) e^(-b t/t_d) for t >= 0,
// 0 for t < 0 (NaN unless t_d > 0); its positive phase ends at t = t_d.
// Copyable; each copy owns its own parser (muParser binds variables by address).
#include <cstdint>
#include <memory>
#include <string>

#include "peridot/core/error.hpp"
#include "peridot/core/vec3.hpp"

namespace mu {
class Parser;
}

namespace peridot {

// An expression's value that is NaN or infinite where a condition needs it: an input error that
// names the expression's deck line and key, its text and value, the time, the node (its id and
// reference position) and, once the run loop adds it, the step.
class NonFiniteValue : public InputError {
 public:
  NonFiniteValue(const SourceLoc& origin, const std::string& text, double value, double t,
                 std::int64_t node, Vec3 at, long step = -1);
  // The same error, met at this step of the run.
  NonFiniteValue at_step(long step) const;

 private:
  SourceLoc origin_;
  std::string text_;
  double value_, t_;
  std::int64_t node_;
  Vec3 at_;
};

class Expression {
 public:
  // Throws std::invalid_argument with muParser's message when the text does not parse or uses
  // a variable other than x, y, z, t. origin: where the deck gives it (for errors).
  explicit Expression(std::string text, SourceLoc origin = {});
  Expression(const Expression& other);
  Expression& operator=(const Expression& other);
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;
  ~Expression();

  double operator()(double x, double y, double z, double t) const;
  // The value at (x, y, z, t); throws NonFiniteValue when it is NaN or infinite. node: the id
  // of the node it is evaluated for (-1: none, as for a surface's position).
  double checked(double x, double y, double z, double t, std::int64_t node = -1) const;
  const std::string& text() const { return text_; }
  const SourceLoc& origin() const { return origin_; }
  bool uses_space() const { return uses_space_; }
  bool uses_time() const { return uses_time_; }

 private:
  struct Impl;
  std::string text_;
  SourceLoc origin_;
  std::unique_ptr<Impl> impl_;
  bool uses_space_ = false, uses_time_ = false;
};

}  // namespace peridot
