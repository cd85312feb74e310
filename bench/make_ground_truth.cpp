// make_ground_truth: correspondence cases whose right answer is known by construction (issue 14,
// "How it is measured"). From one closed mesh it writes, per case, a folder with source.off,
// target.off, true_map.txt (per source vertex its true image on the target, the format of
// `metamorph match`'s source_to_target.txt) and landmarks.pairs; bench/correspondence_eval.py
// runs metamorph on them and measures the error.
//
//   make_ground_truth SOURCE -o DIR [--cases remesh-half,bend,...] [--landmarks FILE]
//                     [--landmark-side source|target] [--resize N] [--seed S] [--force]
//
// Exit codes: 0 done, 1 bad input (the message names the file), 2 bad usage.

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/output_files.h"
#include "core/staging_folder.h"
#include "ground_truth/ground_truth_case.h"
#include "ground_truth/remesh.h"
#include "ground_truth/surface_projection.h"
#include "io/index_file.h"
#include "io/mesh_io.h"
#include "mesh/mesh_topology.h"

namespace gt = metamorph::ground_truth;
using metamorph::InputError;
using metamorph::TriangleMesh;

namespace {

struct Arguments {
  std::string source, output, landmarks, landmark_side = "source";
  std::vector<std::string> cases;
  int resize = 0;
  gt::CaseOptions options;
  bool force = false, same_mesh = false;
};

/// The comment of each line of a text file (after '#', trimmed), by line number from 1.
std::vector<std::string> line_comments(const std::string& file) {
  std::vector<std::string> out{""};
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    const std::size_t hash = line.find('#');
    std::string comment = hash == std::string::npos ? "" : line.substr(hash + 1);
    comment.erase(0, comment.find_first_not_of(" \t"));
    out.push_back(comment);
  }
  return out;
}

/// One side of a --pairs file as source landmarks, with each line's comment ("nose") as note.
std::vector<gt::LandmarkPair> read_landmarks(const std::string& file, bool target_side,
                                             const TriangleMesh& mesh) {
  std::vector<gt::LandmarkPair> out;
  const std::vector<std::string> comments = line_comments(file);
  metamorph::read_index_lines(file, [&](int line, const std::vector<std::string>& words) {
    const auto index =
        words.size() == 2 ? metamorph::parse_index(words[target_side ? 1 : 0]) : std::nullopt;
    if (!index || *index >= mesh.num_vertices())
      throw InputError(file, "line " + std::to_string(line) + ": not a vertex pair of this mesh");
    const std::string note = line < static_cast<int>(comments.size()) ? comments[line] : "";
    out.push_back(
        {static_cast<int>(*index), -1, note.empty() ? "line " + std::to_string(line) : note});
  });
  return out;
}

/// The source remeshed to `vertices`, its landmarks moved to the nearest new vertex.
TriangleMesh resized(const TriangleMesh& mesh, int vertices, std::vector<gt::LandmarkPair>& marks) {
  TriangleMesh out = gt::remesh_to_vertex_count(mesh, {.target_vertices = vertices});
  for (gt::LandmarkPair& m : marks) m.source = gt::nearest_vertex(out, mesh.positions[m.source]);
  return out;
}

int run(const Arguments& args) {
  TriangleMesh source = metamorph::read_mesh(args.source);
  const metamorph::MeshTopology topology = metamorph::validate_mesh(source, args.source);
  if (topology.genus != 0 || !topology.boundary_loops.empty())
    throw InputError(args.source, "not a closed genus-0 mesh");
  std::vector<gt::LandmarkPair> marks;
  if (!args.landmarks.empty())
    marks = read_landmarks(args.landmarks, args.landmark_side == "target", source);
  if (args.resize > 0) source = resized(source, args.resize, marks);
  gt::CaseOptions options = args.options;
  if (args.same_mesh) options.remesh_factor = 0.0;
  std::vector<gt::CaseKind> kinds;
  for (const std::string& name : args.cases) kinds.push_back(gt::case_kind(name));
  if (kinds.empty()) kinds = gt::all_case_kinds();

  metamorph::check_output_path(args.output, metamorph::OutputKind::folder, args.force);
  metamorph::StagingFolder staging(args.output);
  int made_count = 0;
  for (gt::CaseKind kind : kinds) {
    // A shape may not allow a case (a symmetry plane that cuts it into a torus); the others are
    // still made, and the missing one is said on stderr.
    std::optional<gt::GroundTruthCase> made;
    try {
      made = gt::make_case(source, kind, marks, options);
    } catch (const InputError& e) {
      std::cerr << "make_ground_truth: warning: " << args.source << ": no " << gt::case_name(kind)
                << " case: " << e.problem() << '\n';
      continue;
    }
    gt::write_case(staging.path() / gt::case_name(kind), *made);
    ++made_count;
    std::cout << gt::case_name(kind) << ": " << made->source.num_vertices() << " -> "
              << made->target.num_vertices() << " vertices, " << made->landmarks.size()
              << " landmarks\n";
  }
  if (made_count == 0) throw InputError(args.source, "no case could be made");
  staging.commit();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Correspondence cases with a known true map (remeshed, moved, mirrored, bent copies)"};
  Arguments args;
  app.add_option("source", args.source, "Closed genus-0 source mesh")->required();
  app.add_option("-o,--output", args.output, "Output folder, one sub-folder per case")->required();
  app.add_option("--cases", args.cases,
                 "Cases (default all): remesh-half, remesh-double, "
                 "similarity, mirror, mirror-symmetric, bend, joint, stretch")
      ->delimiter(',');
  app.add_option("--landmarks", args.landmarks,
                 "A --pairs file whose one side are landmarks of "
                 "this mesh (default: farthest points)");
  app.add_option("--landmark-side", args.landmark_side, "Which column of --landmarks is this mesh")
      ->check(CLI::IsMember({"source", "target"}));
  app.add_option("--resize", args.resize, "Remesh the source to about N vertices first")
      ->check(CLI::Range(16, 10000000));
  app.add_option("--seed", args.options.seed, "Seed of the random similarity");
  app.add_option("--bend-degrees", args.options.bend_degrees, "Bend angle at each end")
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--joint-degrees", args.options.joint_degrees, "Lean beyond the joint")
      ->check(CLI::Range(0.0, 45.0));
  app.add_option("--stretch", args.options.stretch_factors,
                 "Scale of the stretch case along the principal axes, longest first")
      ->delimiter(',')
      ->check(CLI::Range(0.2, 5.0));
  app.add_flag("--same-mesh", args.same_mesh,
               "Deform the source's own mesh instead of a remeshed copy (same connectivity, "
               "shuffled)");
  app.add_flag("--force", args.force, "Replace the output folder");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return run(args);
  } catch (const metamorph::InputError& e) {
    std::cerr << "make_ground_truth: error: " << e.what() << '\n';
    return 1;
  } catch (const metamorph::UsageError& e) {
    std::cerr << "make_ground_truth: error: " << e.what() << '\n';
    return 2;
  }
}
