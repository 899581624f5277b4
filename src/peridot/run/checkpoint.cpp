#include "peridot/run/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>

#include "peridot/output/file.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/version.hpp"

namespace peridot {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "peridot-checkpoint";

std::uint64_t fnv1a(std::uint64_t h, const char* p, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) {
    h ^= static_cast<unsigned char>(p[k]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string hex(std::uint64_t h) {
  return fmt::format("{:016x}", h);
}

std::int64_t serial_of(const Model& m, std::size_t i) {
  return m.global_index.empty() ? static_cast<std::int64_t>(i)
                                : static_cast<std::int64_t>(m.global_index[i]);
}

}  // namespace

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

namespace {

// The dotted key of line k of an emitted YAML map (from the indentation of the lines above).
std::string key_path(const std::vector<std::string>& lines, std::size_t k) {
  auto indent = [](const std::string& l) { return l.find_first_not_of(' '); };
  auto key = [](const std::string& l) {
    std::string t = l.substr(l.find_first_not_of(' '));
    if (t.rfind("- ", 0) == 0) t = t.substr(2);
    return t.substr(0, t.find(':'));
  };
  if (k >= lines.size()) return "";
  std::vector<std::string> parts = {key(lines[k])};
  std::size_t level = indent(lines[k]);
  for (std::size_t j = k; j-- > 0 && level > 0;) {
    const std::size_t at = indent(lines[j]);
    if (at == std::string::npos || at >= level) continue;
    parts.push_back(key(lines[j]));
    level = at;
  }
  std::string out;
  for (std::size_t q = parts.size(); q-- > 0;) out += (out.empty() ? "" : ".") + parts[q];
  return out;
}

// What differs between the checkpoint's physics text and the deck's: the first line that does.
std::string first_difference(const std::string& saved, const std::string& now) {
  const auto a = split_lines(saved), b = split_lines(now);
  std::size_t k = 0;
  while (k < a.size() && k < b.size() && a[k] == b[k]) ++k;
  if (k == a.size() && k == b.size()) return "a node file's contents differ";
  auto trim = [](const std::string& l) {
    const std::size_t at = l.find_first_not_of(' ');
    return at == std::string::npos ? std::string("(end)") : l.substr(at);
  };
  const std::string where = k < a.size() ? key_path(a, k) : key_path(b, k);
  return fmt::format("at '{}': the checkpoint's deck has '{}', this deck '{}'", where,
                     k < a.size() ? trim(a[k]) : std::string("(nothing)"),
                     k < b.size() ? trim(b[k]) : std::string("(nothing)"));
}

}  // namespace

std::uint64_t physics_hash(const config::Config& cfg) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  h = fnv1a(h, cfg.physics_yaml.data(), cfg.physics_yaml.size());
  for (const auto& b : cfg.blocks) {
    if (!b.node_file) continue;
    std::ifstream in(*b.node_file, std::ios::binary);
    std::vector<char> buf(1 << 16);
    while (in) {
      in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
      h = fnv1a(h, buf.data(), static_cast<std::size_t>(in.gcount()));
    }
  }
  return h;
}

// ---- writing ----

CheckpointOut::CheckpointOut(const config::Config& cfg, const Problem& p, const std::string& solver,
                             long step, double time)
    : p_(p), step_(step) {
  const Model& m = p.model;
  std::vector<std::int64_t> serial(m.num_nodes), counts(m.num_nodes), keys;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    serial[i] = serial_of(m, i);
    counts[i] = static_cast<std::int64_t>(m.families.offset[i + 1] - m.families.offset[i]);
  }
  for (const auto& d : p.loads.dofs) keys.push_back(3 * serial_of(m, d.node) + d.component);
  serial_ = par::gatherv(serial);
  const std::vector<std::int64_t> all_counts = par::gatherv(counts);
  dof_keys_ = par::gatherv(keys);
  if (!par::is_root()) return;
  const std::size_t n = serial_.size();
  std::vector<std::int64_t> by_serial(n, 0);
  for (std::size_t k = 0; k < n; ++k)
    by_serial[static_cast<std::size_t>(serial_[k])] = all_counts[k];
  bond_at_.assign(n + 1, 0);
  for (std::size_t s = 0; s < n; ++s) bond_at_[s + 1] = bond_at_[s] + by_serial[s];
  bond_from_.assign(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) bond_from_[k + 1] = bond_from_[k] + all_counts[k];
  global_bonds_ = static_cast<std::size_t>(bond_at_[n]);

  out_ = std::make_unique<output::H5Out>();
  out_->attribute("format", std::string(kFormat));
  out_->attribute("format_version", kCheckpointFormat);
  out_->attribute("peridot_version", std::string(kVersion));
  out_->attribute("deck", cfg.file);
  out_->attribute("solver", solver);
  out_->attribute("step", static_cast<std::int64_t>(step));
  out_->attribute("time", time);
  out_->attribute("nodes", static_cast<std::int64_t>(n));
  out_->attribute("bonds", static_cast<std::int64_t>(global_bonds_));
  out_->attribute("physics_hash", hex(physics_hash(cfg)));
  out_->attribute("time_step", p.time_step);
  out_->attribute("ranks", static_cast<std::int64_t>(par::size()));
  out_->text("physics", cfg.physics_yaml);
  out_->dataset("model/bond_counts", by_serial);
}

void CheckpointOut::number(const std::string& name, double v) {
  if (out_) out_->dataset(name, std::vector<double>{v});
}
void CheckpointOut::integer(const std::string& name, std::int64_t v) {
  if (out_) out_->dataset(name, std::vector<std::int64_t>{v});
}
void CheckpointOut::values(const std::string& name, const std::vector<double>& v) {
  if (out_) out_->dataset(name, v);
}
void CheckpointOut::text(const std::string& name, const std::string& v) {
  if (out_) out_->text(name, v);
}

void CheckpointOut::nodes(const std::string& name, const double* local, int width) {
  const std::size_t w = static_cast<std::size_t>(width);
  const std::vector<double> mine(local, local + w * p_.model.num_nodes);
  const std::vector<double> all = par::gatherv(mine);
  if (!out_) return;
  std::vector<double> v(all.size());
  for (std::size_t k = 0; k < serial_.size(); ++k)
    for (std::size_t c = 0; c < w; ++c)
      v[static_cast<std::size_t>(serial_[k]) * w + c] = all[k * w + c];
  out_->dataset(name, v);
}

void CheckpointOut::bonds(const std::string& name, const std::vector<double>& local) {
  const std::size_t nb = p_.model.families.offset[p_.model.num_nodes];
  const std::vector<double> mine(local.begin(), local.begin() + static_cast<std::ptrdiff_t>(nb));
  const std::vector<double> all = par::gatherv(mine);
  if (!out_) return;
  std::vector<double> v(global_bonds_);
  for (std::size_t k = 0; k < serial_.size(); ++k)
    std::copy(all.begin() + bond_from_[k], all.begin() + bond_from_[k + 1],
              v.begin() + bond_at_[static_cast<std::size_t>(serial_[k])]);
  out_->dataset(name, v);
}

void CheckpointOut::bonds(const std::string& name, const std::vector<std::uint8_t>& local) {
  const std::size_t nb = p_.model.families.offset[p_.model.num_nodes];
  const std::vector<std::uint8_t> mine(local.begin(),
                                       local.begin() + static_cast<std::ptrdiff_t>(nb));
  const std::vector<std::uint8_t> all = par::gatherv(mine);
  if (!out_) return;
  std::vector<std::uint8_t> v(global_bonds_);
  for (std::size_t k = 0; k < serial_.size(); ++k)
    for (std::int64_t q = bond_from_[k]; q < bond_from_[k + 1]; ++q)
      v[static_cast<std::size_t>(bond_at_[static_cast<std::size_t>(serial_[k])] + q -
                                 bond_from_[k])] = all[static_cast<std::size_t>(q)];
  out_->dataset(name, v);
}

void CheckpointOut::dofs(const std::string& name, const std::vector<double>& per_dof) {
  const std::vector<double> all = par::gatherv(per_dof);
  if (!out_) return;
  std::vector<std::int64_t> sorted = dof_keys_;
  std::sort(sorted.begin(), sorted.end());
  if (!dof_keys_written_) {
    out_->dataset("dof_keys", sorted);
    dof_keys_written_ = true;
  }
  std::vector<double> v(all.size());
  for (std::size_t k = 0; k < dof_keys_.size(); ++k)
    v[static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), dof_keys_[k]) -
                               sorted.begin())] = all[k];
  out_->dataset(name, v);
}

fs::path checkpoint_path(const fs::path& dir, long step) {
  return dir / "checkpoints" / fmt::format("step_{:08}.h5", step);
}

fs::path CheckpointOut::save(const fs::path& dir, long keep) {
  const fs::path path = checkpoint_path(dir, step_);
  std::string error;
  if (out_) {
    try {
      std::error_code ec;
      fs::create_directories(path.parent_path(), ec);
      if (ec)
        throw std::runtime_error(fmt::format("cannot create folder '{}': {}",
                                             path.parent_path().string(), ec.message()));
      out_->save(path);
      out_.reset();
      const auto all = list_checkpoints(dir);
      for (std::size_t k = static_cast<std::size_t>(keep); k < all.size(); ++k)
        fs::remove(all[k], ec);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  par::agree(error);
  return path;
}

std::vector<fs::path> list_checkpoints(const fs::path& dir) {
  std::vector<std::pair<long, fs::path>> found;
  std::error_code ec;
  const fs::path folder = dir / "checkpoints";
  if (!fs::is_directory(folder, ec)) return {};
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    std::string rest;
    const long s = output::step_in_name(e.path().filename().string(), rest);
    if (s >= 0 && rest == ".h5") found.emplace_back(s, e.path());
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<fs::path> out;
  for (auto& f : found) out.push_back(f.second);
  return out;
}

fs::path resolve_checkpoint(const std::string& given) {
  std::error_code ec;
  if (fs::is_regular_file(given, ec)) return given;
  if (fs::is_regular_file(given + ".h5", ec)) return given + ".h5";
  return given;  // CheckpointIn reports it missing
}

// ---- reading ----

CheckpointIn::CheckpointIn(const fs::path& path, const config::Config& cfg, const Problem& p,
                           const std::string& solver)
    : path_(path), p_(p) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError(fmt::format("checkpoint '{}' does not exist{}", name,
                                 fs::exists(path, ec) ? " as a file" : ""));
  try {
    output::H5In f(path);
    if (!f.has_attribute("format") || f.text_attribute("format") != kFormat)
      throw CheckpointDamaged(fmt::format("'{}' is not a Peridot checkpoint", name));
    if (f.integer_attribute("format_version") != kCheckpointFormat)
      throw InputError(
          fmt::format("checkpoint '{}' has format version {}; this Peridot reads version {}", name,
                      f.integer_attribute("format_version"), kCheckpointFormat));
    version_ = f.text_attribute("peridot_version");
    step_ = static_cast<long>(f.integer_attribute("step"));
    time_ = f.number_attribute("time");
    const std::string saved_solver = f.text_attribute("solver");
    if (saved_solver != solver)
      throw InputError(fmt::format("checkpoint '{}' is of a {} run; this deck's solver is {}", name,
                                   saved_solver, solver));
    if (f.text_attribute("physics_hash") != hex(physics_hash(cfg)))
      throw InputError(fmt::format(
          "checkpoint '{}' is of another deck ({}); a restart may change only the output "
          "section{}",
          name, first_difference(f.text("physics"), cfg.physics_yaml),
          solver == "explicit" ? " and the final time (or steps) of an explicit run" : ""));
    const auto nodes = static_cast<std::size_t>(f.integer_attribute("nodes"));
    const auto bonds = static_cast<std::size_t>(f.integer_attribute("bonds"));
    if (nodes != p.global_nodes || bonds != p.global_bonds)
      throw InputError(
          fmt::format("checkpoint '{}' has {} nodes and {} bonds; this deck builds {} and {}", name,
                      nodes, bonds, p.global_nodes, p.global_bonds));
    if (solver == "explicit" && f.number_attribute("time_step") != p.time_step)
      throw InputError(fmt::format(
          "checkpoint '{}' ran with time step {:.17g} s; this deck gives {:.17g} s (a longer "
          "final_time must keep the time step: give solver.time_step, or final_time alone)",
          name, f.number_attribute("time_step"), p.time_step));
    // Everything, now: a damaged dataset fails here, before the run changes anything.
    for (const std::string& d : f.datasets()) {
      switch (f.kind(d)) {
        case 'd':
          doubles_[d] = f.doubles(d);
          break;
        case 'b':
          bytes_[d] = f.bytes(d);
          break;
        case 'i':
          integers_[d] = f.integers(d);
          break;
        case 't':
          texts_[d] = f.text(d);
          break;
        default:
          throw CheckpointDamaged(
              fmt::format("checkpoint '{}': dataset '{}' is of an unknown type", name, d));
      }
    }
  } catch (const CheckpointDamaged&) {
    throw;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw CheckpointDamaged(e.what());
  }
  // The families must be the ones the checkpoint saved.
  const auto it = integers_.find("model/bond_counts");
  if (it == integers_.end() || it->second.size() != p.global_nodes)
    fail("its bond counts are missing");
  bond_offset_.assign(p.global_nodes + 1, 0);
  for (std::size_t s = 0; s < p.global_nodes; ++s)
    bond_offset_[s + 1] = bond_offset_[s] + static_cast<std::uint64_t>(it->second[s]);
  const Model& m = p.model;
  bool same = true;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const auto s = static_cast<std::size_t>(serial_of(m, i));
    same &=
        bond_offset_[s + 1] - bond_offset_[s] == m.families.offset[i + 1] - m.families.offset[i];
  }
  if (par::any(!same)) fail("its families (bonds per node) differ from this deck's");
}

void CheckpointIn::fail(const std::string& what) const {
  throw InputError(fmt::format("checkpoint '{}': {}", path_.string(), what));
}

bool CheckpointIn::has(const std::string& name) const {
  return doubles_.count(name) || bytes_.count(name) || integers_.count(name) || texts_.count(name);
}

const std::vector<double>& CheckpointIn::doubles(const std::string& name, std::size_t size) const {
  const auto it = doubles_.find(name);
  if (it == doubles_.end()) fail(fmt::format("has no dataset '{}'", name));
  if (size != static_cast<std::size_t>(-1) && it->second.size() != size)
    fail(fmt::format("dataset '{}' has {} values, expected {}", name, it->second.size(), size));
  return it->second;
}

double CheckpointIn::number(const std::string& name) const {
  return doubles(name, 1)[0];
}

std::int64_t CheckpointIn::integer(const std::string& name) const {
  const auto it = integers_.find(name);
  if (it == integers_.end() || it->second.size() != 1)
    fail(fmt::format("has no integer '{}'", name));
  return it->second[0];
}

std::vector<double> CheckpointIn::values(const std::string& name) const {
  return doubles(name, static_cast<std::size_t>(-1));
}

std::string CheckpointIn::text(const std::string& name) const {
  const auto it = texts_.find(name);
  if (it == texts_.end()) fail(fmt::format("has no text '{}'", name));
  return it->second;
}

void CheckpointIn::nodes(const std::string& name, double* local, int width) const {
  const std::size_t w = static_cast<std::size_t>(width);
  const std::vector<double>& v = doubles(name, p_.global_nodes * w);
  const Model& m = p_.model;
  for (std::size_t i = 0; i < m.num_local(); ++i) {
    const auto s = static_cast<std::size_t>(serial_of(m, i));
    std::copy(v.begin() + static_cast<std::ptrdiff_t>(s * w),
              v.begin() + static_cast<std::ptrdiff_t>((s + 1) * w), local + i * w);
  }
}

namespace {
template <class T>
std::vector<T> owned_bonds(const Model& m, const std::vector<T>& global,
                           const std::vector<std::uint64_t>& offset) {
  std::vector<T> out(m.families.offset[m.num_nodes]);
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const auto s = static_cast<std::size_t>(serial_of(m, i));
    std::copy(global.begin() + static_cast<std::ptrdiff_t>(offset[s]),
              global.begin() + static_cast<std::ptrdiff_t>(offset[s + 1]),
              out.begin() + static_cast<std::ptrdiff_t>(m.families.offset[i]));
  }
  return out;
}
}  // namespace

std::vector<double> CheckpointIn::bonds(const std::string& name) const {
  return owned_bonds(p_.model, doubles(name, p_.global_bonds), bond_offset_);
}

std::vector<std::uint8_t> CheckpointIn::bond_bytes(const std::string& name) const {
  const auto it = bytes_.find(name);
  if (it == bytes_.end() || it->second.size() != p_.global_bonds)
    fail(fmt::format("has no per-bond bytes '{}'", name));
  return owned_bonds(p_.model, it->second, bond_offset_);
}

std::vector<double> CheckpointIn::dofs(const std::string& name) const {
  const auto it = integers_.find("dof_keys");
  const std::vector<double>& v = values(name);
  if (it == integers_.end() || it->second.size() != v.size())
    fail(fmt::format("its prescribed degrees of freedom ('{}') are incomplete", name));
  const std::vector<std::int64_t>& keys = it->second;
  const Model& m = p_.model;
  std::vector<double> out;
  for (const auto& d : p_.loads.dofs) {
    const std::int64_t key = 3 * serial_of(m, d.node) + d.component;
    const auto at = std::lower_bound(keys.begin(), keys.end(), key);
    if (at == keys.end() || *at != key)
      fail("its prescribed degrees of freedom differ from this deck's");
    out.push_back(v[static_cast<std::size_t>(at - keys.begin())]);
  }
  return out;
}

// ---- the problem's state ----

namespace {
std::string bond_state_name(const StateArray& a) {
  return fmt::format("state/{}/block_{}", a.field.name, a.block);
}
}  // namespace

void save_problem(CheckpointOut& ck, const Problem& p) {
  const Model& m = p.model;
  ck.nodes("model/u", m.u.data(), 3);
  ck.nodes("model/v", m.v.data(), 3);
  ck.nodes("model/f", m.f.data(), 3);
  ck.nodes("model/dissipated", m.dissipated.data(), 1);
  ck.nodes("model/strain_energy_density", m.strain_energy_density.data(), 1);
  if (!m.dilatation.empty()) ck.nodes("model/dilatation", m.dilatation.data(), 1);
  if (!m.temperature_change.empty())
    ck.nodes("model/temperature_change", m.temperature_change.data(), 1);
  ck.bonds("model/intact", m.intact);
  const std::size_t owned_bonds = m.families.offset[m.num_nodes];
  for (std::size_t k = 0; k < m.state.size(); ++k) {
    const StateArray& a = m.state[k];
    if (a.field.where == StateField::Where::Node) {
      ck.nodes("state/" + a.field.name, a.now.data(), a.field.components);
    } else {
      std::vector<double> all(owned_bonds, 0.0);
      std::copy(a.now.begin(), a.now.end(),
                all.begin() + static_cast<std::ptrdiff_t>(a.bond_begin));
      ck.bonds(bond_state_name(a), all);
    }
  }
  for (std::size_t b = 0; b < m.blocks.size(); ++b) {
    const BlockInfo& blk = m.blocks[b];
    for (const auto& kv : p.materials[b]->kept_values(m, blk)) {
      std::vector<double> all(m.num_nodes, 0.0);
      for (std::size_t i = blk.begin; i < blk.end; ++i) all[i] = (*kv.values)[i - kv.base];
      ck.nodes(fmt::format("kept/{}/block_{}", kv.name, b), all.data(), 1);
    }
  }
  if (p.contact) ck.values("contact", p.contact->saved());
  if (p.rigid) ck.values("rigid", p.rigid->saved());
}

void restore_problem(const CheckpointIn& ck, Problem& p) {
  Model& m = p.model;
  ck.nodes("model/u", m.u.data(), 3);
  ck.nodes("model/v", m.v.data(), 3);
  {
    std::vector<double> f(3 * m.num_local());
    ck.nodes("model/f", f.data(), 3);
    std::copy(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(std::min(f.size(), m.f.size())),
              m.f.begin());
  }
  auto per_node = [&](const std::string& name, std::vector<double>& into) {
    std::vector<double> all(m.num_local());
    ck.nodes(name, all.data(), 1);
    into.resize(std::max(into.size(), m.num_nodes));
    std::copy(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(into.size()), into.begin());
  };
  per_node("model/dissipated", m.dissipated);
  per_node("model/strain_energy_density", m.strain_energy_density);
  if (!m.dilatation.empty()) per_node("model/dilatation", m.dilatation);
  if (!m.temperature_change.empty()) per_node("model/temperature_change", m.temperature_change);
  {
    const std::vector<std::uint8_t> intact = ck.bond_bytes("model/intact");
    std::copy(intact.begin(), intact.end(), m.intact.begin());
  }
  for (std::size_t k = 0; k < m.state.size(); ++k) {
    StateArray& a = m.state[k];
    if (a.field.where == StateField::Where::Node) {
      std::vector<double> all(m.num_local() * static_cast<std::size_t>(a.field.components));
      ck.nodes("state/" + a.field.name, all.data(), a.field.components);
      std::copy(all.begin(),
                all.begin() + static_cast<std::ptrdiff_t>(std::min(all.size(), a.now.size())),
                a.now.begin());
    } else {
      const std::vector<double> all = ck.bonds(bond_state_name(a));
      std::copy(all.begin() + static_cast<std::ptrdiff_t>(a.bond_begin),
                all.begin() + static_cast<std::ptrdiff_t>(a.bond_end), a.now.begin());
    }
  }
  for (std::size_t b = 0; b < m.blocks.size(); ++b) {
    const BlockInfo& blk = m.blocks[b];
    for (const auto& kv : p.materials[b]->kept_values(m, blk)) {
      std::vector<double> all(m.num_local());
      ck.nodes(fmt::format("kept/{}/block_{}", kv.name, b), all.data(), 1);
      for (std::size_t i = blk.begin; i < blk.end; ++i) (*kv.values)[i - kv.base] = all[i];
    }
  }
  if (p.contact) p.contact->restore(ck.values("contact"));
  if (p.rigid) p.rigid->restore(ck.values("rigid"));
}

}  // namespace peridot
