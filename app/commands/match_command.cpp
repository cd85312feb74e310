#include "match_command.h"

#include <cstdio>

#include "core/errors.h"
#include "core/output_files.h"
#include "core/staging_folder.h"
#include "correspondence/correspondence_files.h"
#include "io/pairs_file.h"
#include "pipeline/input_mesh.h"
#include "pipeline/patch_pipeline.h"

namespace metamorph {

int run_match(const MatchCommand& command) {
  check_output_path(command.output, OutputKind::folder, command.force);
  const InputMesh source = load_input_mesh(command.source);
  const InputMesh target = load_input_mesh(command.target);
  require_same_kind(source, target);
  CorrespondenceOptions options;
  if (command.pairs) {
    options.seeds =
        read_vertex_pairs(*command.pairs, source.mesh.num_vertices(), target.mesh.num_vertices());
    options.seeds_file = *command.pairs;
    if (options.seeds.size() > 3)
      throw UsageError("match takes 1-3 seed pairs; with 4 or more, morph with --pairs directly");
  }
  const Correspondence c = find_correspondence(source.mesh, target.mesh, options);
  StagingFolder staging(command.output);
  write_correspondence_files(staging.path(), source.mesh, target.mesh, c);
  staging.commit();
  if (!command.quiet) {
    std::printf("metamorph: %zu feature pairs, confidence %.2f (%s), %.2f s\n", c.features.size(),
                c.confidence, c.method.c_str(), c.seconds);
    if (c.unsure)
      std::printf(
          "metamorph: warning: unsure (%s); fix it with `metamorph pick` or a few --pairs\n",
          c.reason.c_str());
  }
  return 0;
}

}  // namespace metamorph

#include <memory>

#include "subcommand.h"

namespace metamorph {

Subcommand add_match_command(CLI::App& app) {
  auto command = std::make_shared<MatchCommand>();
  auto pairs = std::make_shared<std::string>();
  CLI::App* match = app.add_subcommand(
      "match",
      "Write what the automatic correspondence decides: pairs.txt, the dense map "
      "(source_to_target.txt) and colour-coded PLYs");
  match->add_option("source", command->source, "Source mesh")->required();
  match->add_option("target", command->target, "Target mesh")->required();
  match->add_option("-o,--output", command->output, "Output folder (created; see --force)")
      ->required();
  match->add_option("--pairs", *pairs, "1-3 corresponding pairs that seed the matching");
  match->add_flag("--force", command->force, "Replace the output folder if it exists");
  match->add_flag("--quiet", command->quiet, "Print nothing but errors");
  return {match, [command, pairs] {
            if (!pairs->empty()) command->pairs = *pairs;
            return run_match(*command);
          }};
}

}  // namespace metamorph
