#pragma once
// Comparison of two runs' outputs (`peridot post compare RUN_A RUN_B`): the frames of
// fields.pvd matched by position, their nodes matched by the `id` array, the points and every
// point array compared value by value, and history.csv compared column by column. Serial and
// distributed (.pvtu) output compare alike, so it shows that runs on different numbers of ranks
// or threads give the same answers.
#include <filesystem>
#include <string>
#include <vector>

namespace peridot::post {

struct CompareOptions {
  // Largest |a - b| accepted. 0: the values must have the same bits (so -0 differs from +0).
  // NaN equals NaN in any case.
  double tolerance = 0;
};

struct Comparison {
  // One line per difference: an array (or "points", or a history column) that differs, with the
  // largest |a - b| and where; or a structural difference (frame count or times, node ids,
  // arrays or columns present in only one run, history rows).
  std::vector<std::string> differences;
  // What was compared, for the summary line.
  std::size_t frames = 0, nodes = 0, arrays = 0, history_rows = 0, history_columns = 0;
  bool equal() const { return differences.empty(); }
};

// a, b: the output folders of two runs (each with fields.pvd and history.csv). Input errors
// (a missing folder or file, a file that cannot be read, a frame without `id` or with repeated
// ids) are InputErrors.
Comparison compare_runs(const std::filesystem::path& a, const std::filesystem::path& b,
                        const CompareOptions& opt = {});

}  // namespace peridot::post
