#pragma once
// The subcommands of the polyhex binary. Each registers itself on the CLI11 app and runs when
// selected; errors propagate as polyhex::Error subclasses and become exit codes in main.cpp.
#include <CLI/CLI.hpp>
#include <functional>

namespace polyhex::app {

struct GlobalOptions {
  bool quiet = false;
};

/// A registered subcommand: `run` returns the process exit code.
struct Command {
  CLI::App* sub;
  std::function<int()> run;
};

Command add_check(CLI::App& app, const GlobalOptions& g);
Command add_quality(CLI::App& app, const GlobalOptions& g);
Command add_convert(CLI::App& app, const GlobalOptions& g);
Command add_example(CLI::App& app, const GlobalOptions& g);
Command add_polycube(CLI::App& app, const GlobalOptions& g);
Command add_volmap(CLI::App& app, const GlobalOptions& g);
Command add_hex(CLI::App& app, const GlobalOptions& g);
Command add_common(CLI::App& app, const GlobalOptions& g);

}  // namespace polyhex::app
