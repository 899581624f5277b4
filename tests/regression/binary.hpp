#pragma once
// Runs the real peridot binary (PERIDOT_BINARY) in a folder, capturing its exit status, stdout
// and stderr. A run that outlives its time limit is killed (SIGKILL) and reported as such, so
// that a hang fails the test instead of stalling the suite.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace peridot::test {

struct Result {
  int status = -1;  // exit status; 128 + signal when killed by one
  bool signaled = false;
  bool timed_out = false;  // killed for running past the time limit
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct RunLimits {
  double seconds = 120;               // wall-clock limit; then SIGKILL
  std::size_t address_space = 0;      // bytes (RLIMIT_AS); 0: none
  std::vector<std::string> env = {};  // extra NAME=VALUE entries
};

// A peridot process started by start_peridot; finish() waits for it.
struct Process {
  pid_t pid = -1;
  std::string out_file, err_file;
  RunLimits limits;
};

// Starts the peridot binary with args in the folder cwd, its stdout and stderr to files there.
inline Process start_peridot(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                             const RunLimits& limits = {}) {
  static int started = 0;  // each process its own capture files (several may run at once)
  const std::string n = std::to_string(started++);
  const std::string out_file = (cwd / (".stdout" + n)).string(),
                    err_file = (cwd / (".stderr" + n)).string();
  std::vector<std::string> all = {PERIDOT_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The environment, built before the fork: this process's, plus the extra entries.
  std::vector<std::string> env_store = limits.env;  // first: they win over the inherited ones
  for (char** e = environ; *e; ++e) env_store.emplace_back(*e);
  std::vector<char*> env;
  for (auto& e : env_store) env.push_back(e.data());
  env.push_back(nullptr);
  const std::string dir = cwd.string();
  const rlim_t as = static_cast<rlim_t>(limits.address_space);

  const pid_t pid = fork();
  if (pid < 0) {
    ADD_FAILURE() << "fork failed";
    return {};
  }
  if (pid == 0) {  // only async-signal-safe calls until exec
    if (chdir(dir.c_str()) != 0) _exit(126);
    const int fo = open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int fe = open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fo < 0 || fe < 0 || dup2(fo, 1) < 0 || dup2(fe, 2) < 0) _exit(126);
    if (as > 0) {
      const rlimit lim{as, as};
      setrlimit(RLIMIT_AS, &lim);
    }
    execve(argv[0], argv.data(), env.data());
    _exit(127);
  }
  return {pid, out_file, err_file, limits};
}

// Waits for a process started by start_peridot (killing it past its time limit).
inline Result finish(const Process& p) {
  if (p.pid < 0) return {};
  const pid_t pid = p.pid;
  const RunLimits& limits = p.limits;
  const std::string &out_file = p.out_file, &err_file = p.err_file;
  int st = 0;
  Result r;
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    const pid_t w = waitpid(pid, &st, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
        limits.seconds) {
      kill(pid, SIGKILL);
      while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
      }
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFSIGNALED(st)) {
    r.signaled = true;
    r.status = 128 + WTERMSIG(st);
  } else {
    r.status = WEXITSTATUS(st);
  }
  r.out = slurp(out_file);
  r.err = slurp(err_file);
  std::filesystem::remove(out_file);
  std::filesystem::remove(err_file);
  return r;
}

// Runs the peridot binary with args in the folder cwd, capturing stdout and stderr.
inline Result run_peridot(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                          const RunLimits& limits = {}) {
  return finish(start_peridot(args, cwd, limits));
}

inline std::string regex_escape(const std::string& s) {
  static const std::string special = R"(\^$.|?*+()[]{})";
  std::string o;
  for (char c : s) {
    if (special.find(c) != std::string::npos) o += '\\';
    o += c;
  }
  return o;
}

// 200 nodes of steel in a 10 x 10 x 2 mm plate, moving apart ("x" m/s) without failure, with the
// given solver entry ("{time_step: 1.0e-8, steps: 20}"), frames every `every` steps and history
// every step, into out-deck.
inline std::string small_plate_deck(const std::string& solver, long every = 5) {
  return R"(discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: steel, shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.002]}}}
materials:
  steel: {model: pmb, density: 8000, youngs_modulus: 191.0e9}
initial_conditions:
  - {block: plate, velocity: ["x", 0, 0]}
solver: )" +
         solver +
         R"(
output: {directory: out-deck, fields: {every: )" +
         std::to_string(every) + R"(}, history: {every: 1}}
)";
}

// A fresh folder for the running test (named after prefix, the process and the test), removed
// with this object.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            (prefix + "-" + std::to_string(getpid()) + "-" + info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace peridot::test
