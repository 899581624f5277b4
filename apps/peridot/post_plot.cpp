// `peridot post plot OUT [OUT ...]`: history columns against time, the step or another column,
// drawn to a PNG. The drawing is matplotlib's: this command runs python/peridot/plot.py (the
// module that `peridot.post.plot` is in Python) with Debian's python3, passing its arguments on.
// It finds the script at $PERIDOT_PLOT_SCRIPT, else where `cmake --install` puts it beside this
// program (PREFIX/share/peridot/plot.py), else in the source tree the program was built from;
// and the interpreter at $PERIDOT_PYTHON, else the python3 found when Peridot was configured.
// `run_drawing` runs plot.py's sibling scripts (plot_fragments.py) from the same folder.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "peridot/core/error.hpp"
#include "post_commands.hpp"

namespace peridot::cli {
namespace {

namespace fs = std::filesystem;

// The drawing script `name` (plot.py or a sibling of it in python/peridot).
fs::path drawing_script(const std::string& name) {
  std::vector<fs::path> tried;
  std::error_code ec;
  if (const char* env = std::getenv("PERIDOT_PLOT_SCRIPT")) {
    const fs::path script = fs::path(env).parent_path() / name;
    if (!fs::is_regular_file(env, ec) || !fs::is_regular_file(script, ec))
      throw InputError(
          fmt::format("PERIDOT_PLOT_SCRIPT='{}': no such file{} (expected the path "
                      "of python/peridot/plot.py, with {} beside it)",
                      env, fs::is_regular_file(env, ec) ? " as " + script.string() : "", name));
    return script;
  }
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) tried.push_back(self.parent_path().parent_path() / "share" / "peridot" / name);
  tried.push_back(fs::path(PERIDOT_PLOT_SCRIPT_SOURCE).parent_path() / name);
  std::string where;
  for (const auto& p : tried) {
    if (fs::is_regular_file(p, ec)) return p;
    where += "\n  " + p.string();
  }
  throw InputError("peridot post: its drawing script " + name + " is not at any of:" + where +
                   "\n(set PERIDOT_PLOT_SCRIPT to python/peridot/plot.py of Peridot's sources)");
}

std::string python() {
  if (const char* env = std::getenv("PERIDOT_PYTHON")) return env;
  return PERIDOT_PLOT_PYTHON;
}

// Runs argv[0] (looked up on PATH when it has no '/') and returns its exit status.
int run_program(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(fmt::format("fork: {}", std::strerror(errno)));
  if (pid == 0) {
    execvp(argv[0], argv.data());
    std::fprintf(stderr,
                 "peridot post: cannot run '%s': %s (it needs Python 3 with matplotlib; "
                 "Debian: python3-matplotlib; PERIDOT_PYTHON names another interpreter)\n",
                 argv[0], std::strerror(errno));
    _exit(2);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(fmt::format("waitpid: {}", std::strerror(errno)));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  throw std::runtime_error(fmt::format("peridot post: {} ended by signal {}", args[0],
                                       WIFSIGNALED(status) ? WTERMSIG(status) : 0));
}

}  // namespace

int run_drawing(const std::string& script, const std::vector<std::string>& args) {
  std::vector<std::string> all{python(), drawing_script(script).string()};
  all.insert(all.end(), args.begin(), args.end());
  std::fflush(stdout);
  return run_program(all);
}

void add_post_plot(CLI::App& post, std::function<int()>& action) {
  struct Args {
    std::vector<std::string> outs, columns;
    std::string x = "time", output, csv, title;
    bool logy = false;
  };
  auto a = std::make_shared<Args>();
  auto* c = post.add_subcommand(
      "plot", "History columns against time, the step or another column, as a PNG");
  c->add_option("out_dirs", a->outs, "Output folder(s) of `peridot run` (or history CSV files)")
      ->required();
  c->add_option("--columns", a->columns,
                "One panel: columns, comma-separated; patterns (*_energy) and -NAME (the negative) "
                "allowed. Repeat for more panels (default: the energies)")
      ->allow_extra_args(false);
  c->add_option("--x", a->x, "Horizontal axis: time, step or a column (-NAME allowed)");
  c->add_option("-o,--output", a->output, "The PNG (OUT/plot.png)");
  c->add_option("--csv", a->csv, "Also write what was drawn as CSV");
  c->add_option("--title", a->title, "Title (the runs' folder names)");
  c->add_flag("--logy", a->logy, "Logarithmic vertical axes");
  c->callback([a, &action] {
    action = [a] {
      std::vector<std::string> args;
      for (const auto& col : a->columns) args.push_back("--columns=" + col);
      args.push_back("--x=" + a->x);
      if (!a->output.empty()) args.push_back("--output=" + a->output);
      if (!a->csv.empty()) args.push_back("--csv=" + a->csv);
      if (!a->title.empty()) args.push_back("--title=" + a->title);
      if (a->logy) args.push_back("--logy");
      args.push_back("--");  // the folders, even one whose name starts with '-'
      args.insert(args.end(), a->outs.begin(), a->outs.end());
      return run_drawing("plot.py", args);
    };
  });
}

}  // namespace peridot::cli
