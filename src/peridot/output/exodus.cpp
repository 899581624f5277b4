#include "peridot/output/exodus.hpp"

#include <exodusII.h>
#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "peridot/output/record.hpp"

namespace peridot::output {

namespace {

// The library's last error, as text.
std::string library_error(int status) {
  const char* msg = nullptr;
  const char* func = nullptr;
  int code = 0;
  ex_get_err(&msg, &func, &code);
  std::string why = msg && *msg ? msg : "";
  if (status < 0 || code != 0) {
    // netCDF's and the system's codes: a positive code is errno (ENOSPC, EFBIG, EDQUOT, EIO).
    const int c = code != 0 ? code : status;
    if (c > 0) why += (why.empty() ? "" : ": ") + std::system_category().message(c);
  }
  return why.empty() ? fmt::format("error {}", status) : why;
}

[[noreturn]] void fail(const std::filesystem::path& path, const char* what, int status) {
  throw std::runtime_error(fmt::format("writing the Exodus file '{}' failed ({}): {}",
                                       path.string(), what, library_error(status)));
}

void check(const std::filesystem::path& path, const char* what, int status) {
  if (status < 0) fail(path, what, status);
}

int to_int(std::size_t n, const std::filesystem::path& path) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error(fmt::format(
        "cannot write the Exodus file '{}': {} entries are more than it holds", path.string(), n));
  return static_cast<int>(n);
}

// Names as the C API takes them.
struct Names {
  explicit Names(const std::vector<std::string>& names) : text(names) {
    for (auto& s : text) ptr.push_back(s.data());
  }
  std::vector<std::string> text;
  std::vector<char*> ptr;
};

std::size_t longest(const std::vector<std::string>& a, std::size_t at_least) {
  std::size_t n = at_least;
  for (const auto& s : a) n = std::max(n, s.size());
  return n;
}

double component(const PointArray& a, std::size_t i, int c) {
  return std::visit(
      [&](auto p) {
        return static_cast<double>(
            p[i * static_cast<std::size_t>(a.components) + static_cast<std::size_t>(c)]);
      },
      a.data);
}

std::vector<std::string> nodal_names_of(const std::vector<PointArray>& arrays) {
  std::vector<std::string> names;
  for (const auto& a : arrays)
    for (auto& n : exodus_variable_names(a.name, a.components)) names.push_back(std::move(n));
  return names;
}

// Opened read-only, with names up to the longest the file holds; closed on destruction.
struct ReadFile {
  explicit ReadFile(const std::filesystem::path& p) : path(p) {
    int cpu = sizeof(double), io = 0;
    float version = 0;
    id = ex_open(p.c_str(), EX_READ, &cpu, &io, &version);
    if (id < 0)
      throw std::runtime_error(
          fmt::format("cannot read the Exodus file '{}': {}", p.string(), library_error(id)));
    const auto used = ex_inquire_int(id, EX_INQ_DB_MAX_USED_NAME_LENGTH);
    ex_set_max_name_length(id, static_cast<int>(std::max<std::int64_t>(used, 32)));
  }
  ~ReadFile() {
    if (id >= 0) ex_close(id);
  }
  ReadFile(const ReadFile&) = delete;
  ReadFile& operator=(const ReadFile&) = delete;
  void ok(const char* what, int status) const {
    if (status < 0)
      throw std::runtime_error(fmt::format("cannot read the Exodus file '{}' ({}): {}",
                                           path.string(), what, library_error(status)));
  }
  std::vector<std::string> names(ex_entity_type type, int count) const {
    const auto len = static_cast<std::size_t>(ex_inquire_int(id, EX_INQ_DB_MAX_USED_NAME_LENGTH));
    std::vector<std::string> text(static_cast<std::size_t>(count),
                                  std::string(std::max<std::size_t>(len, 32) + 1, '\0'));
    std::vector<char*> ptr;
    for (auto& s : text) ptr.push_back(s.data());
    if (count > 0) {
      if (type == EX_NODAL || type == EX_GLOBAL)
        ok("variable names", ex_get_variable_names(id, type, count, ptr.data()));
      else
        ok("names", ex_get_names(id, type, ptr.data()));
    }
    for (auto& s : text) s.resize(s.find('\0'));
    return text;
  }
  std::filesystem::path path;
  int id = -1;
};

}  // namespace

std::filesystem::path exodus_rank_path(const std::filesystem::path& base, int rank, int ranks) {
  if (ranks <= 1) return base;
  const int width = static_cast<int>(std::to_string(ranks).size());
  return base.string() + fmt::format(".{:0{}}.{:0{}}", ranks, width, rank, width);
}

std::vector<std::string> exodus_variable_names(const std::string& name, int components) {
  if (components == 1) return {name};
  if (components == 3) return {name + "X", name + "Y", name + "Z"};
  // A symmetric tensor in the frames' order xx, yy, zz, xy, yz, xz (xz = zx).
  if (components == 6)
    return {name + "XX", name + "YY", name + "ZZ", name + "XY", name + "YZ", name + "ZX"};
  std::vector<std::string> out;
  for (int c = 1; c <= components; ++c) out.push_back(fmt::format("{}_{}", name, c));
  return out;
}

ExodusWriter::ExodusWriter(const std::filesystem::path& path, const ExodusLayout& layout,
                           const std::vector<PointArray>& arrays,
                           const std::vector<std::string>& globals)
    : path_(path), num_nodes_(layout.num_nodes) {
  record(path);
  ex_opts(0);  // errors are reported here, not printed; never abort
  int cpu = sizeof(double), io = sizeof(double);
  file_ = ex_create(path.c_str(), EX_CLOBBER, &cpu, &io);
  if (file_ < 0) fail(path, "create", file_);
  try {
    define(layout, arrays, globals);
  } catch (...) {
    ex_close(std::exchange(file_, -1));  // a failure half way: the file is closed, not leaked
    throw;
  }
}

void ExodusWriter::define(const ExodusLayout& layout, const std::vector<PointArray>& arrays,
                          const std::vector<std::string>& globals) {
  const std::filesystem::path& path = path_;
  const std::vector<std::string> nodal = nodal_names_of(arrays);
  num_nodal_ = nodal.size();
  num_globals_ = globals.size();
  std::vector<std::string> all = nodal;
  all.insert(all.end(), globals.begin(), globals.end());
  all.insert(all.end(), layout.block_names.begin(), layout.block_names.end());
  check(path, "name length", ex_set_max_name_length(file_, static_cast<int>(longest(all, 32))));

  const int n = to_int(layout.num_nodes, path);
  const int blocks = to_int(layout.block_names.size(), path);
  check(path, "ex_put_init", ex_put_init(file_, layout.title.c_str(), 3, n, n, blocks, 0, 0));
  std::vector<double> x(layout.num_nodes), y(layout.num_nodes), z(layout.num_nodes);
  for (std::size_t i = 0; i < layout.num_nodes; ++i) {
    x[i] = layout.points[3 * i];
    y[i] = layout.points[3 * i + 1];
    z[i] = layout.points[3 * i + 2];
  }
  check(path, "coordinates", ex_put_coord(file_, x.data(), y.data(), z.data()));
  {
    Names coord({"x", "y", "z"});
    check(path, "coordinate names", ex_put_coord_names(file_, coord.ptr.data()));
  }
  // The spheres, block by block (in node order within a block); the element map follows them.
  std::vector<int> element_map;
  for (int b = 0; b < blocks; ++b) {
    std::vector<int> conn;
    std::vector<double> attr;
    for (std::size_t i = 0; i < layout.num_nodes; ++i) {
      if (layout.block[i] != b) continue;
      conn.push_back(static_cast<int>(i) + 1);
      const double v = layout.volume[i];
      attr.push_back(std::cbrt(3.0 * v / (4.0 * std::numbers::pi)));  // the radius
      attr.push_back(v);
      element_map.push_back(static_cast<int>(layout.id[i] + 1));
    }
    const int count = static_cast<int>(conn.size());
    check(path, "element block",
          ex_put_block(file_, EX_ELEM_BLOCK, b + 1, "SPHERE", count, 1, 0, 0, 2));
    check(path, "block name",
          ex_put_name(file_, EX_ELEM_BLOCK, b + 1,
                      layout.block_names[static_cast<std::size_t>(b)].c_str()));
    Names attr_names({"radius", "volume"});
    check(path, "attribute names",
          ex_put_attr_names(file_, EX_ELEM_BLOCK, b + 1, attr_names.ptr.data()));
    if (count > 0) {
      check(path, "connectivity",
            ex_put_conn(file_, EX_ELEM_BLOCK, b + 1, conn.data(), nullptr, nullptr));
      check(path, "attributes", ex_put_attr(file_, EX_ELEM_BLOCK, b + 1, attr.data()));
    }
  }
  std::vector<int> node_map(layout.num_nodes);
  for (std::size_t i = 0; i < layout.num_nodes; ++i) {
    if (layout.id[i] + 1 > INT_MAX) fail(path, "node map: a global id above 2^31", -1);
    node_map[i] = static_cast<int>(layout.id[i] + 1);
  }
  if (n > 0) {
    check(path, "node map", ex_put_id_map(file_, EX_NODE_MAP, node_map.data()));
    check(path, "element map", ex_put_id_map(file_, EX_ELEM_MAP, element_map.data()));
  }
  if (num_globals_ > 0) {
    check(path, "global variables",
          ex_put_variable_param(file_, EX_GLOBAL, to_int(num_globals_, path)));
    Names g(globals);
    check(path, "global variable names",
          ex_put_variable_names(file_, EX_GLOBAL, to_int(num_globals_, path), g.ptr.data()));
  }
  // A rank without nodes has no nodal variables (the library defines none without nodes).
  if (num_nodal_ > 0 && n > 0) {
    check(path, "nodal variables",
          ex_put_variable_param(file_, EX_NODAL, to_int(num_nodal_, path)));
    Names nn(nodal);
    check(path, "nodal variable names",
          ex_put_variable_names(file_, EX_NODAL, to_int(num_nodal_, path), nn.ptr.data()));
  }
  check(path, "ex_update", ex_update(file_));
}

ExodusWriter::ExodusWriter(ExodusWriter&& o) noexcept
    : path_(std::move(o.path_)),
      file_(std::exchange(o.file_, -1)),
      num_nodes_(o.num_nodes_),
      num_nodal_(o.num_nodal_),
      num_globals_(o.num_globals_),
      steps_(o.steps_) {}

ExodusWriter::~ExodusWriter() {
  if (file_ >= 0) ex_close(file_);
}

void ExodusWriter::close() {
  if (file_ < 0) return;
  const int status = ex_close(std::exchange(file_, -1));
  if (status < 0) fail(path_, "close", status);
}

void ExodusWriter::step(double time, const std::vector<PointArray>& arrays,
                        const std::vector<double>& globals) {
  if (file_ < 0) throw std::logic_error("ExodusWriter::step after close");
  if (globals.size() != num_globals_)
    throw std::logic_error(fmt::format("ExodusWriter::step: {} global values for {} variables",
                                       globals.size(), num_globals_));
  const int s = static_cast<int>(steps_) + 1;  // Exodus counts time steps from 1
  check(path_, "time", ex_put_time(file_, s, &time));
  std::vector<double> values(num_nodes_);
  int var = 0;
  for (const auto& a : arrays)
    for (int c = 0; c < a.components; ++c) {
      ++var;
      for (std::size_t i = 0; i < num_nodes_; ++i) values[i] = component(a, i, c);
      if (num_nodes_ > 0)
        check(path_, "nodal variable",
              ex_put_nodal_var(file_, s, var, static_cast<int64_t>(num_nodes_), values.data()));
    }
  if (static_cast<std::size_t>(var) != num_nodal_)
    throw std::logic_error("ExodusWriter::step: the arrays differ from the file's variables");
  if (num_globals_ > 0)
    check(path_, "global variables",
          ex_put_glob_vars(file_, s, to_int(num_globals_, path_), globals.data()));
  check(path_, "ex_update", ex_update(file_));
  ++steps_;
}

ExodusWriter ExodusWriter::resume(const std::filesystem::path& path, std::size_t keep,
                                  const std::vector<PointArray>& arrays,
                                  const std::vector<std::string>& globals, std::size_t num_nodes,
                                  const std::int64_t* ids) {
  const ExodusResults old = read_exodus_results(path);
  // The file must hold this rank's nodes, in this order: another partition (another number of
  // ranks, or a folder's leftover files) would put the new steps' values on the wrong nodes.
  bool same_nodes = old.num_nodes == num_nodes && old.node_map.size() == num_nodes;
  for (std::size_t i = 0; same_nodes && i < num_nodes; ++i)
    same_nodes = old.node_map[i] == ids[i] + 1;
  if (!same_nodes)
    throw std::runtime_error(fmt::format(
        "cannot continue the Exodus file '{}': its {} nodes are not this run's {} (a run "
        "continued on another number of ranks, or a file of another run: move it away)",
        path.string(), old.num_nodes, num_nodes));
  if ((old.num_nodes > 0 && old.nodal_names != nodal_names_of(arrays)) ||
      old.global_names != globals)
    throw std::runtime_error(fmt::format(
        "cannot continue the Exodus file '{}': its variables are not this run's", path.string()));
  if (keep > old.times.size())
    throw std::runtime_error(
        fmt::format("cannot continue the Exodus file '{}': it holds {} time "
                    "steps, the checkpoint's run had written {}",
                    path.string(), old.times.size(), keep));
  // The layout again, from the file.
  ExodusLayout layout;
  layout.title = old.title;
  layout.num_nodes = old.num_nodes;
  std::vector<double> points(3 * old.num_nodes), volume(old.num_nodes);
  std::vector<std::int32_t> block(old.num_nodes);
  std::vector<std::int64_t> id(old.num_nodes);
  for (std::size_t i = 0; i < old.num_nodes; ++i) {
    points[3 * i] = old.x[i];
    points[3 * i + 1] = old.y[i];
    points[3 * i + 2] = old.z[i];
    id[i] = old.node_map[i] - 1;
  }
  for (std::size_t b = 0; b < old.blocks.size(); ++b) {
    const auto& bl = old.blocks[b];
    layout.block_names.push_back(bl.name);
    for (std::size_t e = 0; e < bl.count; ++e) {
      const auto node = static_cast<std::size_t>(bl.connectivity[e] - 1);
      block[node] = static_cast<std::int32_t>(b);
      volume[node] = bl.attributes[2 * e + 1];
    }
  }
  layout.points = points.data();
  layout.volume = volume.data();
  layout.block = block.data();
  layout.id = id.data();
  const std::filesystem::path tmp = path.string() + ".tmp";
  std::error_code ec;
  try {
    ExodusWriter w(tmp, layout, arrays, globals);
    for (std::size_t s = 0; s < keep; ++s) {
      // Each variable as a one-component array of the file's values.
      std::vector<PointArray> a;
      const std::vector<std::string> names = nodal_names_of(arrays);
      for (std::size_t v = 0; v < names.size(); ++v)
        a.push_back({names[v], 1, old.num_nodes > 0 ? old.nodal[s][v].data() : nullptr});
      w.step(old.times[s], a, old.globals[s]);
    }
    w.close();
  } catch (...) {
    std::filesystem::remove(tmp, ec);  // no half-written copy left beside the file
    throw;
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw std::runtime_error(
        fmt::format("cannot replace the Exodus file '{}': {}", path.string(), ec.message()));
  ExodusWriter out;
  out.path_ = path;
  out.num_nodes_ = old.num_nodes;
  out.num_nodal_ = nodal_names_of(arrays).size();
  out.num_globals_ = globals.size();
  out.steps_ = keep;
  int cpu = sizeof(double), io = sizeof(double);
  float version = 0;
  out.file_ = ex_open(path.c_str(), EX_WRITE, &cpu, &io, &version);
  if (out.file_ < 0) fail(path, "open", out.file_);
  check(path, "name length",
        ex_set_max_name_length(
            out.file_, static_cast<int>(std::max<std::int64_t>(
                           ex_inquire_int(out.file_, EX_INQ_DB_MAX_USED_NAME_LENGTH), 32))));
  return out;
}

const std::vector<double>& ExodusResults::nodal_values(std::size_t s,
                                                       const std::string& name) const {
  const auto it = std::find(nodal_names.begin(), nodal_names.end(), name);
  if (it == nodal_names.end() || s >= nodal.size())
    throw std::runtime_error(fmt::format("no nodal variable '{}' at time step {}", name, s + 1));
  return nodal[s][static_cast<std::size_t>(it - nodal_names.begin())];
}

ExodusResults read_exodus_results(const std::filesystem::path& path) {
  ex_opts(0);
  ReadFile f(path);
  ExodusResults r;
  char title[MAX_LINE_LENGTH + 1] = {0};
  int dim = 0, nodes = 0, elems = 0, blocks = 0, nsets = 0, ssets = 0;
  f.ok("ex_get_init", ex_get_init(f.id, title, &dim, &nodes, &elems, &blocks, &nsets, &ssets));
  r.title = title;
  r.num_nodes = static_cast<std::size_t>(nodes);
  r.x.resize(r.num_nodes);
  r.y.resize(r.num_nodes);
  r.z.resize(r.num_nodes);
  if (nodes > 0) f.ok("coordinates", ex_get_coord(f.id, r.x.data(), r.y.data(), r.z.data()));
  std::vector<int> map(r.num_nodes);
  if (nodes > 0) f.ok("node map", ex_get_id_map(f.id, EX_NODE_MAP, map.data()));
  r.node_map.assign(map.begin(), map.end());
  map.resize(static_cast<std::size_t>(elems));
  if (elems > 0) f.ok("element map", ex_get_id_map(f.id, EX_ELEM_MAP, map.data()));
  r.element_map.assign(map.begin(), map.end());
  std::vector<int> ids(static_cast<std::size_t>(blocks));
  if (blocks > 0) f.ok("block ids", ex_get_ids(f.id, EX_ELEM_BLOCK, ids.data()));
  const std::vector<std::string> block_names = f.names(EX_ELEM_BLOCK, blocks);
  for (int b = 0; b < blocks; ++b) {
    ExodusResults::Block bl;
    bl.id = ids[static_cast<std::size_t>(b)];
    bl.name = block_names[static_cast<std::size_t>(b)];
    char type[MAX_STR_LENGTH + 1] = {0};
    int count = 0, per = 0, edges = 0, faces = 0, attrs = 0;
    f.ok("element block",
         ex_get_block(f.id, EX_ELEM_BLOCK, bl.id, type, &count, &per, &edges, &faces, &attrs));
    bl.type = type;
    bl.count = static_cast<std::size_t>(count);
    bl.nodes_per = per;
    std::vector<int> conn(bl.count * static_cast<std::size_t>(per));
    if (!conn.empty())
      f.ok("connectivity", ex_get_conn(f.id, EX_ELEM_BLOCK, bl.id, conn.data(), nullptr, nullptr));
    bl.connectivity.assign(conn.begin(), conn.end());
    if (attrs > 0) {
      std::vector<std::string> names(static_cast<std::size_t>(attrs), std::string(256, '\0'));
      std::vector<char*> ptr;
      for (auto& s : names) ptr.push_back(s.data());
      f.ok("attribute names", ex_get_attr_names(f.id, EX_ELEM_BLOCK, bl.id, ptr.data()));
      for (auto& s : names) s.resize(s.find('\0'));
      bl.attribute_names = names;
      bl.attributes.resize(bl.count * static_cast<std::size_t>(attrs));
      if (count > 0)
        f.ok("attributes", ex_get_attr(f.id, EX_ELEM_BLOCK, bl.id, bl.attributes.data()));
    }
    r.blocks.push_back(std::move(bl));
  }
  const int steps = static_cast<int>(ex_inquire_int(f.id, EX_INQ_TIME));
  r.times.resize(static_cast<std::size_t>(steps));
  if (steps > 0) f.ok("times", ex_get_all_times(f.id, r.times.data()));
  int num_nodal = 0, num_global = 0;
  f.ok("nodal variables", ex_get_variable_param(f.id, EX_NODAL, &num_nodal));
  f.ok("global variables", ex_get_variable_param(f.id, EX_GLOBAL, &num_global));
  r.nodal_names = f.names(EX_NODAL, num_nodal);
  r.global_names = f.names(EX_GLOBAL, num_global);
  for (int s = 1; s <= steps; ++s) {
    auto& step = r.nodal.emplace_back();
    for (int v = 1; v <= num_nodal; ++v) {
      auto& values = step.emplace_back(r.num_nodes);
      if (nodes > 0) f.ok("nodal values", ex_get_nodal_var(f.id, s, v, nodes, values.data()));
    }
    auto& g = r.globals.emplace_back(static_cast<std::size_t>(num_global));
    if (num_global > 0) f.ok("global values", ex_get_glob_vars(f.id, s, num_global, g.data()));
  }
  return r;
}

}  // namespace peridot::output
