#pragma once
// One subcommand of the metamorph CLI: each app/commands/*_command.cpp registers its options on
// the CLI11 parser and returns what to run once the command line is parsed. main.cpp only
// dispatches to the one that was given.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace metamorph {

struct Subcommand {
  CLI::App* app = nullptr;   ///< the parsed subcommand (`*app` is true when it was given)
  std::function<int()> run;  ///< runs it; returns the exit code, throws metamorph errors
};

/// Every floating-point option is checked with this first: CLI::Range lets NaN through (every
/// comparison with it is false) and no option of metamorph means anything at infinity.
extern const CLI::Validator finite_number;

/// Help texts shared by several subcommands.
extern const std::string force_help;
extern const std::string fps_help;
extern const std::string compress_help;

// One registration function per subcommand, in the order `metamorph --help` lists them.
Subcommand add_morph_command(CLI::App& app);
Subcommand add_extract_command(CLI::App& app);
Subcommand add_view_command(CLI::App& app);
Subcommand add_pick_command(CLI::App& app);
Subcommand add_render_command(CLI::App& app);
Subcommand add_generate_command(CLI::App& app);
Subcommand add_nearest_command(CLI::App& app);
Subcommand add_match_command(CLI::App& app);
Subcommand add_eval_command(CLI::App& app);

}  // namespace metamorph
