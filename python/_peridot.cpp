// The C++ side of the `peridot` Python module (python/peridot/__init__.py is the side users
// call): decks between YAML and Python objects, runs and checks of a parsed deck, and the
// readers of a run's output (history.csv, the frames, `post cracks`, `post fragments`) into
// numpy arrays. Input errors become peridot.InputError with the message the command line
// prints (FILE:LINE:COL: error: 'KEY': ...), failed runs peridot.RunFailure.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/core/error.hpp"
#include "peridot/post/cracks.hpp"
#include "peridot/post/csv.hpp"
#include "peridot/post/fragments.hpp"
#include "peridot/post/frames.hpp"
#include "peridot/post/impact.hpp"
#include "peridot/run/simulation.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

// A YAML scalar as Python takes it: quoted text stays a string; otherwise an integer, a
// number, a boolean (true/false), null, or the text.
py::object from_yaml(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return py::none();
    case YAML::NodeType::Sequence: {
      py::list l;
      for (const auto& e : n) l.append(from_yaml(e));
      return l;
    }
    case YAML::NodeType::Map: {
      py::dict d;
      for (const auto& kv : n) d[py::str(kv.first.Scalar())] = from_yaml(kv.second);
      return d;
    }
    case YAML::NodeType::Scalar:
      break;
  }
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return py::str(s);  // quoted
  long long i = 0;
  double x = 0;
  bool b = false;
  if (YAML::convert<long long>::decode(n, i)) return py::int_(i);
  if (YAML::convert<double>::decode(n, x)) return py::float_(x);
  if (s == "true" || s == "false" || s == "True" || s == "False") {
    YAML::convert<bool>::decode(n, b);
    return py::bool_(b);
  }
  return py::str(s);
}

void emit(YAML::Emitter& out, const py::handle& o, const std::string& where) {
  if (o.is_none()) {
    out << YAML::Null;
  } else if (py::isinstance<py::bool_>(o)) {
    out << (o.cast<bool>() ? "true" : "false");
  } else if (py::isinstance<py::int_>(o)) {
    out << o.cast<long long>();
  } else if (py::isinstance<py::float_>(o)) {
    // Python's repr: the shortest text that reads back as the same double.
    out << py::repr(o).cast<std::string>();
  } else if (py::isinstance<py::str>(o)) {
    const std::string s = o.cast<std::string>();
    // Text that YAML would read as a number, a boolean or a structure stays text.
    bool plain = false;
    try {
      const YAML::Node probe = YAML::Load(s.empty() ? "''" : s);
      plain = probe.IsScalar() && from_yaml(probe).get_type().is(py::str().get_type()) &&
              probe.Scalar() == s;
    } catch (const YAML::Exception&) {
      plain = false;  // not even valid YAML on its own, as "{x" or "a: [b"
    }
    if (plain)
      out << s;
    else
      out << YAML::DoubleQuoted << s;
  } else if (py::isinstance<py::dict>(o)) {
    out << YAML::BeginMap;
    for (const auto& kv : o.cast<py::dict>()) {
      if (!py::isinstance<py::str>(kv.first))
        throw py::type_error(where + ": deck keys must be strings, got " +
                             py::repr(kv.first).cast<std::string>());
      const std::string key = kv.first.cast<std::string>();
      out << YAML::Key << key << YAML::Value;
      emit(out, kv.second, where.empty() ? key : where + "." + key);
    }
    out << YAML::EndMap;
  } else if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o)) {
    out << YAML::Flow << YAML::BeginSeq;
    std::size_t k = 0;
    for (const auto& e : o) emit(out, e, where + "[" + std::to_string(k++) + "]");
    out << YAML::EndSeq;
  } else if (py::hasattr(o, "tolist")) {  // numpy scalars and arrays
    emit(out, o.attr("tolist")(), where);
  } else {
    throw py::type_error(where +
                         ": a deck holds dicts, lists, strings, numbers, booleans and "
                         "None, not " +
                         py::repr(o).cast<std::string>());
  }
}

std::string to_yaml(const py::dict& deck) {
  YAML::Emitter out;
  out.SetIndent(2);
  emit(out, deck, "");
  return std::string(out.c_str()) + "\n";
}

// The run's stop request (peridot::g_stop_requested) on Ctrl-C, for the run's duration.
std::sig_atomic_t g_interrupted = 0;
extern "C" void on_sigint(int) {
  g_interrupted = 1;
  peridot::g_stop_requested = true;
}

int run_parsed(const std::string& text, const std::string& name, const std::string& base_dir,
               const std::string& output, int threads, bool progress) {
  const peridot::config::Config cfg = peridot::config::parse_deck(text, name, base_dir);
  peridot::RunOptions opts;
  opts.output_dir = output;
  opts.threads = threads;
  opts.quiet = !progress;
  peridot::g_stop_requested = false;
  g_interrupted = 0;
  int status = 0;
  {
    py::gil_scoped_release free;
    auto* previous = std::signal(SIGINT, on_sigint);
    try {
      status = peridot::run_config(cfg, opts);
    } catch (...) {
      std::signal(SIGINT, previous);
      throw;
    }
    std::signal(SIGINT, previous);
  }
  if (g_interrupted) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  return status;
}

py::array_t<double> matrix(const std::vector<double>& v, std::size_t rows, std::size_t cols) {
  py::array_t<double> a(cols == 1 ? std::vector<py::ssize_t>{static_cast<py::ssize_t>(rows)}
                                  : std::vector<py::ssize_t>{static_cast<py::ssize_t>(rows),
                                                             static_cast<py::ssize_t>(cols)});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict history(const std::string& out_dir) {
  const peridot::post::NumericCsv h = peridot::post::read_numeric_csv(
      fs::path(out_dir) / "history.csv", "the history.csv that `peridot run` writes");
  py::dict d;
  for (std::size_t c = 0; c < h.header.size(); ++c) {
    std::vector<double> col(h.rows.size());
    for (std::size_t r = 0; r < h.rows.size(); ++r) col[r] = h.rows[r][c];
    d[py::str(h.header[c])] = matrix(col, col.size(), 1);
  }
  return d;
}

py::list frames(const std::string& out_dir) {
  py::list l;
  for (const auto& f : peridot::post::read_pvd(out_dir))
    l.append(py::make_tuple(f.time, f.file.string()));
  return l;
}

py::dict frame(const std::string& file) {
  const peridot::post::Frame f = peridot::post::read_frame(file);
  py::dict d;
  d["reference_position"] = matrix(f.points, f.num_points, 3);
  for (const auto& a : f.arrays) {
    const auto c = static_cast<std::size_t>(a.components);
    d[py::str(a.name)] = matrix(f.doubles(a.name), f.num_points, c);
  }
  return d;
}

py::list point(const peridot::Vec3& p) {
  return py::make_tuple(p.x, p.y, p.z).cast<py::list>();
}

py::dict cracks(const std::string& out_dir, double threshold, const std::string& which) {
  peridot::post::CrackOptions opt;
  opt.threshold = threshold;
  const peridot::post::CrackHistory h = peridot::post::analyze_output(out_dir, opt, which);
  py::list fl;
  for (const auto& fc : h.frames) {
    py::list branches, tips, forks;
    for (const auto& b : fc.branches) {
      py::dict e;
      e["seed"] = b.seed;
      e["length"] = b.length;
      e["angle_deg"] = b.chord_angle_deg;
      e["initial_angle_deg"] = b.initial_angle_deg;
      e["initial_signed_angle_deg"] = b.initial_signed_angle_deg;
      e["tip"] = b.tip;
      branches.append(e);
    }
    for (const auto& t : fc.tips) {
      py::dict e;
      e["seed"] = t.seed;
      e["track"] = t.track;
      e["position"] = point(t.position);
      e["length"] = t.length;
      e["speed"] = t.speed;
      tips.append(e);
    }
    for (const auto& k : fc.forks) {
      py::dict e;
      e["seed"] = k.seed;
      e["position"] = point(k.position);
      e["branches"] = k.branches;
      forks.append(e);
    }
    py::dict f;
    f["frame"] = fc.frame;
    f["time"] = fc.time;
    f["branches"] = branches;
    f["tips"] = tips;
    f["forks"] = forks;
    fl.append(f);
  }
  py::list seeds, events;
  for (const auto& s : h.seeds) seeds.append(point(s));
  for (const auto& e : h.events) {
    py::dict d;
    d["seed"] = e.seed;
    d["frame"] = e.frame;
    d["time"] = e.time;
    d["position"] = point(e.position);
    events.append(d);
  }
  py::dict out;
  out["seeds"] = seeds;
  out["seed_origin"] = h.seed_origin;
  out["spacing"] = h.spacing;
  out["horizon"] = h.horizon;
  out["frames"] = fl;
  out["branching_events"] = events;
  return out;
}

py::dict fragments(const std::string& out_dir, long step, long min_nodes, double strain_rate,
                   double fracture_energy, double density) {
  peridot::post::FragmentPostOptions opt;
  opt.step = step;
  opt.min_nodes = static_cast<std::size_t>(min_nodes);
  opt.strain_rate = strain_rate;
  opt.fracture_energy = fracture_energy;
  opt.density = density;
  const peridot::post::FragmentPost p = peridot::post::analyze_fragments(out_dir, opt);
  std::vector<double> mass, diameter;
  for (const auto& r : p.distribution) {
    mass.push_back(r.mass);
    diameter.push_back(r.diameter);
  }
  // summary_step_N.json's fields, then the counted fragments' masses and diameters.
  py::dict d = py::module_::import("json").attr("loads")(peridot::post::fragment_summary(p).dump());
  d["mass"] = matrix(mass, mass.size(), 1);
  d["diameter"] = matrix(diameter, diameter.size(), 1);
  return d;
}

py::dict impact(const std::string& out_dir, const std::string& projectile,
                const std::string& target, const std::vector<double>& axis, double threshold,
                double circle, int frame) {
  if (axis.size() != 3) throw py::value_error("impact: axis must have 3 components");
  peridot::post::ImpactOptions opt;
  opt.projectile = projectile;
  opt.target = target;
  opt.axis = {axis[0], axis[1], axis[2]};
  opt.threshold = threshold;
  opt.circle = circle;
  opt.frame = frame;
  const peridot::post::ImpactMeasure m = peridot::post::measure_impact(out_dir, opt);
  auto face = [](const peridot::post::FaceMeasure& f) {
    py::dict d;
    d["level"] = f.level;
    d["nodes"] = f.nodes;
    d["hole_radius"] = f.hole_radius;
    d["circle"] = f.circle;
    d["radial_cracks"] = f.radial_cracks;
    return d;
  };
  py::dict d;
  d["time"] = m.time;
  d["initial_velocity"] = m.initial_velocity;
  d["exit_velocity"] = m.exit_velocity;
  d["spacing"] = m.spacing;
  d["center"] = point(m.center);
  d["front"] = face(m.front);
  d["back"] = face(m.back);
  return d;
}

}  // namespace

PYBIND11_MODULE(_peridot, m) {
  m.doc() = "Peridot's C++ core for the peridot Python package";
  static py::exception<peridot::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<peridot::RunFailure> run_failure(m, "RunFailure", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const peridot::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const peridot::RunFailure& e) {
      PyErr_SetString(run_failure.ptr(), e.what());
    } catch (const YAML::Exception& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    }
  });
  m.def(
      "load_yaml",
      [](const std::string& path) {
        if (!fs::exists(path)) throw peridot::InputError(path + ": no such deck file");
        try {
          return from_yaml(YAML::LoadFile(path));
        } catch (const YAML::Exception& e) {
          throw peridot::InputError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                                    std::to_string(e.mark.column + 1) +
                                    ": error: malformed YAML: " + e.msg);
        }
      },
      "The YAML file as Python objects (dicts, lists, str, int, float, bool, None).");
  m.def("to_yaml", &to_yaml, "A deck (a dict) as YAML text.");
  m.def(
      "check",
      [](const std::string& text, const std::string& name, const std::string& base_dir) {
        peridot::config::parse_deck(text, name, base_dir);
      },
      "Parses and checks deck text (InputError on a bad deck).");
  m.def(
      "check_model",
      [](const std::string& text, const std::string& name, const std::string& base_dir,
         int threads) {
        const auto cfg = peridot::config::parse_deck(text, name, base_dir);
        peridot::RunOptions opts;
        opts.threads = threads;
        py::gil_scoped_release free;
        return peridot::check_config(cfg, opts);
      },
      "`peridot check` on deck text: builds the model and prints its size.");
  m.def("run", &run_parsed, py::arg("text"), py::arg("name"), py::arg("base_dir"),
        py::arg("output"), py::arg("threads") = 0, py::arg("progress") = false,
        "Runs deck text into the output folder; returns the exit status.");
  m.def("history", &history, "history.csv of an output folder: {column: array}.");
  m.def("frames", &frames, "The frames of an output folder: [(time, file)].");
  m.def("frame", &frame, "One frame file: {array name: array}, reference_position included.");
  m.def("cracks", &cracks, py::arg("out_dir"), py::arg("threshold") = 0.35,
        py::arg("frames") = "all", "`peridot post cracks` of an output folder, as dicts.");
  m.def("impact", &impact, py::arg("out_dir"), py::arg("projectile") = "rod",
        py::arg("target") = "tile", py::arg("axis") = std::vector<double>{0, 0, 1},
        py::arg("threshold") = 0.4, py::arg("circle") = 0.0, py::arg("frame") = -1,
        "`peridot post impact` of an output folder, as a dict.");
  m.def("fragments", &fragments, py::arg("out_dir"), py::arg("step") = -1, py::arg("min_nodes") = 1,
        py::arg("strain_rate") = 0.0, py::arg("fracture_energy") = 0.0, py::arg("density") = 0.0,
        "`peridot post fragments` of an output folder, as a dict.");
}
