#pragma once
// A scalar expression of x, y, z (reference coordinates) and t, parsed by muParser.
// Copyable; each copy owns its own parser (muParser binds variables by address).
#include <memory>
#include <string>

namespace mu {
class Parser;
}

namespace peridot {

class Expression {
 public:
  // Throws std::invalid_argument with muParser's message when the text does not parse or uses
  // a variable other than x, y, z, t.
  explicit Expression(std::string text);
  Expression(const Expression& other);
  Expression& operator=(const Expression& other);
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;
  ~Expression();

  double operator()(double x, double y, double z, double t) const;
  const std::string& text() const { return text_; }
  bool uses_space() const { return uses_space_; }
  bool uses_time() const { return uses_time_; }

 private:
  struct Impl;
  std::string text_;
  std::unique_ptr<Impl> impl_;
  bool uses_space_ = false, uses_time_ = false;
};

}  // namespace peridot
