// `metamorph pick SOURCE TARGET`: the picker page and its data, served on 127.0.0.1; the page
// saves a --pairs file through the server.

#include <unistd.h>

#include <iostream>
#include <memory>

#include "browser_pages.h"
#include "pipeline/input_mesh.h"
#include "serve.h"
#include "subcommand.h"

namespace metamorph {
namespace {

namespace fs = std::filesystem;

struct PickArgs {
  std::string source, target, output = "pairs.txt", folder;
  int port = 8765;
  bool no_serve = false;
};

int run_pick(const PickArgs& a) {
  const InputMesh source_mesh = load_input_mesh(a.source), target_mesh = load_input_mesh(a.target);
  const fs::path folder = a.folder.empty() ? fs::temp_directory_path() /
                                                 ("metamorph-pick-" + std::to_string(::getpid()))
                                           : fs::path(a.folder);
  fs::create_directories(folder / "viewer");
  install_page(folder / "viewer");
  write_pick_data(folder / "pick.json", source_mesh, target_mesh);
  if (a.no_serve) return 0;
  const fs::path pairs_file = fs::absolute(a.output);
  // The save token is only in the printed address: no other site can learn it (serve.h).
  const std::string token = make_token();
  serve_folder(folder, {.port = a.port,
                        .on_listening =
                            [&](int port) {
                              std::cout << "metamorph: pick at http://127.0.0.1:" << port
                                        << "/viewer/index.html?pick&token=" << token << " (saves "
                                        << pairs_file.string() << "; Ctrl-C to stop)" << std::endl;
                            },
                        .post_path = "/save-pairs",
                        .on_post =
                            [&](const std::string& body) {
                              return save_pairs(body, pairs_file, source_mesh, target_mesh);
                            },
                        .post_token = token});
  return 0;
}

}  // namespace

Subcommand add_pick_command(CLI::App& app) {
  auto a = std::make_shared<PickArgs>();
  CLI::App* pick = app.add_subcommand(
      "pick", "Pick corresponding points on two meshes in the browser and save a --pairs file");
  pick->add_option("source", a->source, "Source mesh")->required();
  pick->add_option("target", a->target, "Target mesh")->required();
  pick->add_option("-o,--output", a->output, "Pairs file the page saves")->default_val("pairs.txt");
  pick->add_option("--folder", a->folder,
                   "Folder for the page and its data (default: a temporary one)");
  pick->add_option("--port", a->port, "Port on 127.0.0.1 (0: any free one)")
      ->check(CLI::Range(0, 65535))
      ->default_val(8765);
  pick->add_flag("--no-serve", a->no_serve, "Only write the page and its data");
  return {pick, [a] { return run_pick(*a); }};
}

}  // namespace metamorph
