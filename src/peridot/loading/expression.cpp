#include "peridot/loading/expression.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <muParser.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace peridot {

struct Expression::Impl {
  mu::Parser parser;
  double x = 0, y = 0, z = 0, t = 0;
};

namespace {
std::string non_finite_message(const std::string& text, double value, double t, std::int64_t node,
                               Vec3 at, long step) {
  std::string where = step >= 0 ? fmt::format("step {}, ", step) : std::string();
  where += fmt::format("t = {:.6g} s", t);
  if (node >= 0)
    where += fmt::format(", node {} at ({:.6g}, {:.6g}, {:.6g})", node, at.x, at.y, at.z);
  return fmt::format(
      "expression '{}' gives {} at {}: a condition's value must be a finite "
      "number",
      text, std::isnan(value) ? std::string("NaN") : fmt::format("{}", value), where);
}
// The Friedlander blast wave (REFERENCE.md, "Pressure and blast"): p_s (1 - tau) e^(-b tau),
// tau = t / t_d, for t >= 0 and 0 before; past t_d it goes on into its negative phase. NaN
// (a non-finite condition, an input error) unless t_d > 0.
double friedlander(double t, double p_s, double t_d, double b) {
  if (!(t_d > 0)) return std::numeric_limits<double>::quiet_NaN();
  if (t < 0) return 0.0;
  const double tau = t / t_d;
  return p_s * (1.0 - tau) * std::exp(-b * tau);
}

// "sinn(t)": muParser says only "Unexpected parenthesis"; name the word before the parenthesis
// when it is not a function, and list the functions.
std::optional<std::string> unknown_function(const mu::Parser& p, const std::string& text,
                                            const mu::Parser::exception_type& e) {
  if (e.GetCode() != mu::ecUNEXPECTED_PARENS) return std::nullopt;
  std::size_t end = static_cast<std::size_t>(e.GetPos());
  if (end > text.size() || end == 0 || text[end] != '(') return std::nullopt;
  while (end > 0 && text[end - 1] == ' ') --end;
  std::size_t begin = end;
  while (begin > 0 &&
         (std::isalnum(static_cast<unsigned char>(text[begin - 1])) || text[begin - 1] == '_'))
    --begin;
  if (begin == end) return std::nullopt;
  const std::string word = text.substr(begin, end - begin);
  const auto& functions = p.GetFunDef();
  if (functions.count(word)) return std::nullopt;
  std::vector<std::string> names;
  for (const auto& [name, f] : functions) names.push_back(name);
  return fmt::format("'{}' is not a function (the functions: {})", word, fmt::join(names, ", "));
}
}  // namespace

NonFiniteValue::NonFiniteValue(const SourceLoc& origin, const std::string& text, double value,
                               double t, std::int64_t node, Vec3 at, long step)
    : InputError(origin, non_finite_message(text, value, t, node, at, step)),
      origin_(origin),
      text_(text),
      value_(value),
      t_(t),
      node_(node),
      at_(at) {}

NonFiniteValue NonFiniteValue::at_step(long step) const {
  return NonFiniteValue(origin_, text_, value_, t_, node_, at_, step);
}

Expression::Expression(std::string text, SourceLoc origin)
    : text_(std::move(text)), origin_(std::move(origin)), impl_(std::make_unique<Impl>()) {
  try {
    auto& p = impl_->parser;
    p.DefineVar("x", &impl_->x);
    p.DefineVar("y", &impl_->y);
    p.DefineVar("z", &impl_->z);
    p.DefineVar("t", &impl_->t);
    p.DefineConst("pi", 3.14159265358979323846);
    p.DefineFun("friedlander", friedlander);
    p.SetExpr(text_);
    for (const auto& [name, ptr] : p.GetUsedVar()) {
      (void)ptr;
      if (name == "t")
        uses_time_ = true;
      else
        uses_space_ = true;
    }
    p.Eval();  // reports syntax errors that only show at evaluation
    // muParser reads "1,5" as two results and returns the last: a decimal comma would pass as 5.
    if (p.GetNumResults() > 1)
      throw std::invalid_argument(fmt::format(
          "it gives {} values separated by commas; a comma is not a decimal point (write 1.5 "
          "for one and a half)",
          p.GetNumResults()));
  } catch (const mu::Parser::exception_type& e) {
    throw std::invalid_argument(unknown_function(impl_->parser, text_, e).value_or(e.GetMsg()));
  }
}

Expression::Expression(const Expression& other) : Expression(other.text_, other.origin_) {}
Expression& Expression::operator=(const Expression& other) {
  if (this != &other) *this = Expression(other.text_, other.origin_);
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

double Expression::checked(double x, double y, double z, double t, std::int64_t node) const {
  const double value = (*this)(x, y, z, t);
  if (!std::isfinite(value)) throw NonFiniteValue(origin_, text_, value, t, node, {x, y, z});
  return value;
}

}  // namespace peridot
