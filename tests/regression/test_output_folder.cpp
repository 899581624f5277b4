// The output folder, with the real binary: a run records the files it writes
// (.peridot-files) and the next run removes those and nothing of the user's, `peridot post`'s
// files (cracks/) included; a run holds the folder's lock (.peridot.lock, with its pid), so a
// second run into it is refused while the first lives and a dead run's lock is taken over;
// log.txt is written as the run goes and a failure to write it fails the run; SIGHUP stops a
// run like SIGTERM.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "binary.hpp"

namespace {

namespace fs = std::filesystem;
using peridot::test::finish;
using peridot::test::Result;
using peridot::test::run_peridot;
using peridot::test::slurp;
using peridot::test::start_peridot;

// 200 nodes; `steps` steps of 10 ns, a frame every `every`.
std::string deck(long steps, long every = 5) {
  return peridot::test::small_plate_deck(
      "{time_step: 1.0e-8, steps: " + std::to_string(steps) + "}", every);
}

class OutputFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<peridot::test::ScratchDir>("peridot-output");
    dir_ = scratch_->path();
    out_ = dir_ / "out";
  }
  void TearDown() override { scratch_.reset(); }
  std::string write_deck(long steps, long every = 5) {
    const fs::path p = dir_ / ("deck-" + std::to_string(steps) + ".yaml");
    std::ofstream(p) << deck(steps, every);
    return p.string();
  }
  Result run(long steps, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {"run", write_deck(steps), "-o", out_.string(), "-q", "-t",
                                     "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_peridot(args, dir_);
  }
  static void touch(const fs::path& p, const std::string& text = "the user's\n") {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }
  std::unique_ptr<peridot::test::ScratchDir> scratch_;
  fs::path dir_, out_;
};

TEST_F(OutputFolder, RunRemovesOnlyWhatAnEarlierRunRecorded) {
  ASSERT_EQ(run(10).status, 0);
  const std::string record = slurp(out_ / ".peridot-files");
  for (const char* f : {"fields.pvd", "history.csv", "run.json", "log.txt",
                        "fields/step_00000000.vtu", "fields/step_00000010.vtu"})
    EXPECT_NE(record.find(std::string(f) + "\n"), std::string::npos) << f << " in:\n" << record;
  EXPECT_FALSE(fs::exists(out_ / ".peridot.lock")) << "the lock outlived the run";
  // `peridot post` adds its files to the record.
  const Result post = run_peridot({"post", "cracks", out_.string()}, dir_);
  ASSERT_EQ(post.status, 0) << post.err;
  ASSERT_TRUE(fs::exists(out_ / "cracks" / "paths.csv"));
  EXPECT_NE(slurp(out_ / ".peridot-files").find("cracks/paths.csv\n"), std::string::npos);
  // The user's files, some named like Peridot's.
  touch(out_ / "notes.txt");
  touch(out_ / "fields" / "step_99999999.vtu");
  touch(out_ / "cracks" / "mine.csv");
  touch(out_ / "history.csv.bak");
  // A shorter run: the earlier run's frame 10 and post's CSV files go, the user's files stay.
  ASSERT_EQ(run(5).status, 0);
  EXPECT_TRUE(fs::exists(out_ / "fields" / "step_00000005.vtu"));
  EXPECT_FALSE(fs::exists(out_ / "fields" / "step_00000010.vtu"));
  EXPECT_FALSE(fs::exists(out_ / "cracks" / "paths.csv"));
  for (const char* f :
       {"notes.txt", "fields/step_99999999.vtu", "cracks/mine.csv", "history.csv.bak"})
    EXPECT_EQ(slurp(out_ / f), "the user's\n") << f;
  // Once post's files are gone and the folder is empty, the folder goes too.
  fs::remove(out_ / "cracks" / "mine.csv");
  ASSERT_EQ(run_peridot({"post", "cracks", out_.string()}, dir_).status, 0);
  ASSERT_EQ(run(5).status, 0);
  EXPECT_FALSE(fs::exists(out_ / "cracks"));
}

TEST_F(OutputFolder, FolderWithoutARecordIsLeftAlone) {
  touch(out_ / "fields.pvd", "an older run's\n");
  touch(out_ / "fields" / "step_00000007.vtu");
  const Result r = run(5, {});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out_ / "fields" / "step_00000007.vtu")) << "not recorded: kept";
  EXPECT_NE(slurp(out_ / "fields.pvd"), "an older run's\n") << "the run's own file replaces it";
  EXPECT_NE(slurp(out_ / "log.txt").find("left no record of its files"), std::string::npos)
      << slurp(out_ / "log.txt");
}

// A long run holds the lock: a second run into the folder is refused; SIGHUP then stops the
// first like SIGTERM (exit status 130, run.json "interrupted"), and its log.txt has the lines
// written so far before it ends.
TEST_F(OutputFolder, SecondRunIsRefusedWhileTheFirstHoldsTheLockAndSighupStopsIt) {
  const peridot::test::Process first = start_peridot(
      {"run", write_deck(100000000, 10000000), "-o", out_.string(), "-q", "-t", "1"}, dir_);
  const auto start = std::chrono::steady_clock::now();
  while (!(fs::exists(out_ / ".peridot.lock") && fs::exists(out_ / "fields.pvd")) &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(out_ / ".peridot.lock"));
  EXPECT_NE(slurp(out_ / ".peridot.lock").find(std::to_string(first.pid) + " "), std::string::npos)
      << slurp(out_ / ".peridot.lock");
  EXPECT_NE(slurp(out_ / "log.txt").find("output: " + out_.string()), std::string::npos)
      << "log.txt is written as the run goes:\n"
      << slurp(out_ / "log.txt");
  const Result second = run(5);
  EXPECT_EQ(second.status, 1) << second.err;
  EXPECT_NE(second.err.find("is in use by peridot process " + std::to_string(first.pid)),
            std::string::npos)
      << second.err;
  EXPECT_TRUE(fs::exists(out_ / "fields" / "step_00000000.vtu")) << "the first run's files";
  kill(first.pid, SIGHUP);
  const Result r = finish(first);
  EXPECT_FALSE(r.signaled) << "killed by SIGHUP";
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_NE(slurp(out_ / "run.json").find("\"status\": \"interrupted\""), std::string::npos);
  EXPECT_FALSE(fs::exists(out_ / ".peridot.lock"));
  EXPECT_NE(slurp(out_ / "log.txt").find("interrupted after"), std::string::npos);
}

TEST_F(OutputFolder, LockOfADeadRunIsTakenOver) {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  int st = 0;
  waitpid(child, &st, 0);  // its pid now belongs to no process
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  touch(out_ / ".peridot.lock", std::to_string(child) + " " + host + "\n");
  const Result r = run(5);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(out_ / "log.txt").find("the lock of process " + std::to_string(child)),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out_ / ".peridot.lock"));
}

TEST_F(OutputFolder, LockOfAnotherHostIsRespected) {
  touch(out_ / ".peridot.lock", "4242 some-other-host\n");
  const Result r = run(5);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("in use by peridot process 4242 on some-other-host"), std::string::npos)
      << r.err;
  EXPECT_EQ(slurp(out_ / ".peridot.lock"), "4242 some-other-host\n") << "not ours to remove";
  EXPECT_FALSE(fs::exists(out_ / "run.json"));
}

// A log.txt that cannot be written (here: a full disk) fails the run like any output, and
// run.json says so.
TEST_F(OutputFolder, LogThatCannotBeWrittenFailsTheRun) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  fs::create_directories(out_);
  fs::create_symlink("/dev/full", out_ / "log.txt");
  const Result r = run(5);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("peridot: error: writing '" + (out_ / "log.txt").string() + "' failed"),
            std::string::npos)
      << r.err;
  EXPECT_NE(slurp(out_ / "run.json").find("\"status\": \"failed\""), std::string::npos)
      << "run.json, which can be written, says the run failed";
  EXPECT_FALSE(fs::exists(out_ / ".peridot.lock"));
}

}  // namespace
