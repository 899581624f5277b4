#pragma once
// `peridot post ...`: each subcommand registers itself on the `post` command and, when it is
// the one given, sets `action` to the function that runs it (exit status 0, or an exception).
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace peridot::cli {

// The comma-separated numbers of an option's value ("0.1,2,3"), in order. InputError "OPTION
// 'TEXT': 'ITEM' is not a number", with " (EXPECTED)" after it when expected is given.
std::vector<double> parse_numbers(const std::string& option, const std::string& text,
                                  const std::string& expected = "");

// Runs python/peridot/SCRIPT (plot.py, plot_fragments.py: post_plot.cpp says where it is found)
// with matplotlib's interpreter and these arguments; returns its exit status.
int run_drawing(const std::string& script, const std::vector<std::string>& args);

void add_post_cracks(CLI::App& post, std::function<int()>& action);
void add_post_impact(CLI::App& post, std::function<int()>& action);
void add_post_compare(CLI::App& post, std::function<int()>& action);
void add_post_fragments(CLI::App& post, std::function<int()>& action);
void add_post_plot(CLI::App& post, std::function<int()>& action);
void add_post_jintegral(CLI::App& post, std::function<int()>& action);
// `peridot import peridigm` (import_peridigm.cpp), registered the same way on the app.
void add_import(CLI::App& app, std::function<int()>& action);

}  // namespace peridot::cli
