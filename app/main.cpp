// metamorph: morph one triangle mesh into another of different connectivity by progressive
// connectivity transformation (Lin & Lee, IEEE TVCG 11(1), 2005).
//
// Each subcommand lives in app/commands/ (its options and what it runs); this file only builds
// the parser, dispatches to the subcommand given and turns errors into exit codes:
// 0 done, 1 bad input (the message names the file), 2 bad usage, 3 internal error.

#include <CLI/CLI.hpp>
#include <iostream>
#include <vector>

#include "commands/subcommand.h"
#include "core/errors.h"
#include "core/interrupt_cleanup.h"

namespace {

int run(int argc, char** argv) {
  using namespace metamorph;
  CLI::App app{
      "metamorph: morphs one triangle mesh into another of different connectivity by progressive\n"
      "connectivity transformation (VRO, VSO and ESO scheduled by feature priorities).",
      "metamorph"};
  app.set_version_flag("--version", std::string("metamorph ") + METAMORPH_VERSION);
  app.require_subcommand(1);
  // Usage errors are one line like every other error (CLI11 adds a "Run with --help" line).
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("metamorph: usage error: ") + e.what() + "\n";
  });
  const std::vector<Subcommand> subcommands = {
      add_morph_command(app),   add_extract_command(app), add_view_command(app),
      add_pick_command(app),    add_render_command(app),  add_generate_command(app),
      add_nearest_command(app), add_match_command(app),   add_eval_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  for (const Subcommand& subcommand : subcommands)
    if (*subcommand.app) return subcommand.run();
  throw InternalError("no subcommand was run");
}

}  // namespace

int main(int argc, char** argv) {
  // SIGINT / SIGTERM: temporary outputs are removed and the exit status says "interrupted".
  metamorph::install_interrupt_cleanup();
  try {
    return run(argc, argv);
  } catch (const metamorph::InputError& e) {
    std::cerr << "metamorph: error: " << e.what() << '\n';
    return 1;
  } catch (const metamorph::UsageError& e) {
    std::cerr << "metamorph: usage error: " << e.what() << '\n';
    return 2;
  } catch (const metamorph::InternalError& e) {
    std::cerr << "metamorph: internal error (a bug, please report it): " << e.what() << '\n';
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "metamorph: unexpected error: " << e.what() << '\n';
    return 3;
  }
}
