#include "peridot/model/state.hpp"

#include <stdexcept>
#include <utility>

namespace peridot {

MaterialState& MaterialState::operator=(const MaterialState& o) {
  if (this == &o) return *this;
  arrays_.clear();
  for (const auto& a : o.arrays_) arrays_.push_back(std::make_unique<StateArray>(*a));
  return *this;
}

StateArray& MaterialState::declare(const StateField& field, std::size_t block, std::size_t n_local,
                                   std::size_t bond_begin, std::size_t bond_end) {
  const bool per_node = field.where == StateField::Where::Node;
  if (per_node) {
    if (StateArray* a = find(field.name, block)) {
      if (a->field.components != field.components || a->field.kind != field.kind ||
          a->field.exchange != field.exchange || a->field.dissipation != field.dissipation)
        throw std::invalid_argument("material state '" + field.name +
                                    "' is declared twice with different layouts");
      a->field.output = a->field.output || field.output;
      return *a;
    }
  }
  if (field.components < 1) throw std::invalid_argument("material state without components");
  if (field.dissipation && (!per_node || field.components != 1))
    throw std::invalid_argument("a dissipation state must be one value per node");
  auto a = std::make_unique<StateArray>();
  a->field = field;
  a->block = block;
  const std::size_t n = per_node ? n_local : bond_end - bond_begin;
  a->bond_begin = per_node ? 0 : bond_begin;
  a->bond_end = per_node ? 0 : bond_end;
  const auto width = static_cast<std::size_t>(field.components);
  a->now.assign(width * n, 0.0);
  if (field.kind == StateField::Kind::History) a->next.assign(width * n, 0.0);
  arrays_.push_back(std::move(a));
  return *arrays_.back();
}

StateArray* MaterialState::find(const std::string& name, std::size_t block) {
  for (auto& a : arrays_)
    if (a->field.name == name && (a->field.where == StateField::Where::Node || a->block == block))
      return a.get();
  return nullptr;
}

const StateArray* MaterialState::find(const std::string& name, std::size_t block) const {
  for (const auto& a : arrays_)
    if (a->field.name == name && (a->field.where == StateField::Where::Node || a->block == block))
      return a.get();
  return nullptr;
}

StateArray& MaterialState::at(const std::string& name, std::size_t block) {
  StateArray* a = find(name, block);
  if (!a) throw std::logic_error("material state '" + name + "' was not declared");
  return *a;
}

void MaterialState::commit() {
  for (auto& a : arrays_)
    if (a->field.kind == StateField::Kind::History) a->now.swap(a->next);
}

std::size_t MaterialState::memory_bytes() const {
  std::size_t bytes = 0;
  for (const auto& a : arrays_) bytes += sizeof(double) * (a->now.capacity() + a->next.capacity());
  return bytes;
}

}  // namespace peridot
