#include "peridot/loading/expression.hpp"

#include <muParser.h>

#include <stdexcept>

namespace peridot {

struct Expression::Impl {
  mu::Parser parser;
  double x = 0, y = 0, z = 0, t = 0;
};

Expression::Expression(std::string text) : text_(std::move(text)), impl_(std::make_unique<Impl>()) {
  try {
    auto& p = impl_->parser;
    p.DefineVar("x", &impl_->x);
    p.DefineVar("y", &impl_->y);
    p.DefineVar("z", &impl_->z);
    p.DefineVar("t", &impl_->t);
    p.DefineConst("pi", 3.14159265358979323846);
    p.SetExpr(text_);
    for (const auto& [name, ptr] : p.GetUsedVar()) {
      (void)ptr;
      if (name == "t")
        uses_time_ = true;
      else
        uses_space_ = true;
    }
    p.Eval();  // reports syntax errors that only show at evaluation
  } catch (const mu::Parser::exception_type& e) {
    throw std::invalid_argument(e.GetMsg());
  }
}

Expression::Expression(const Expression& other) : Expression(other.text_) {}
Expression& Expression::operator=(const Expression& other) {
  if (this != &other) *this = Expression(other.text_);
  return *this;
}
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;
Expression::~Expression() = default;

double Expression::operator()(double x, double y, double z, double t) const {
  impl_->x = x;
  impl_->y = y;
  impl_->z = z;
  impl_->t = t;
  return impl_->parser.Eval();
}

}  // namespace peridot
