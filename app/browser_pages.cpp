#include "browser_pages.h"

#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/errors.h"
#include "core/output_files.h"
#include "layout/feature_selection.h"
#include "pipeline/closed_layout.h"
#include "serve.h"

namespace metamorph {
namespace fs = std::filesystem;

void install_page(const fs::path& folder) {
  const fs::path page = viewer_page();
  fs::create_directories(folder);
  const fs::path temporary = folder / ".index.html.tmp";
  fs::copy_file(page, temporary, fs::copy_options::overwrite_existing);
  fs::rename(temporary, folder / "index.html");
}

namespace {

nlohmann::json pairs_json(const std::vector<VertexPair>& pairs) {
  nlohmann::json out = nlohmann::json::array();
  for (const VertexPair& p : pairs) out.push_back({p.source, p.target});
  return out;
}

/// What the picker starts from on two closed meshes: the automatic correspondence's features
/// (`metamorph match`'s pairs.txt) and its runner-up map at the same source features, the
/// alternative one click away; the rigid fit's features when the stage finds too few (or only
/// reflected maps), as the morph does.
void add_automatic_pairs(nlohmann::json& data, const InputMesh& source, const InputMesh& target) {
  if (!source.topology.boundary_loops.empty() || !target.topology.boundary_loops.empty()) return;
  const std::optional<Correspondence> c =
      source.topology.genus == 0 && target.topology.genus == 0
          ? closed_pair_correspondence(source, target, ClosedLayoutOptions{})
          : std::nullopt;
  std::vector<VertexPair> pairs;
  if (c && !c->reflected) pairs = feature_pairs(*c);
  if (pairs.size() < 4)
    pairs = c ? choose_features(source.mesh, target.mesh, c->extrinsic_fit)
              : choose_features(source.mesh, target.mesh);
  data["pairs"] = pairs_json(pairs);
  if (!c) return;
  data["automatic"] = {
      {"method", c->method}, {"confidence", c->confidence}, {"unsure", c->unsure ? c->reason : ""}};
  if (const std::vector<VertexPair> runner = runner_up_pairs(*c);
      runner.size() >= 4 && !c->reflected)
    data["runner_up"] = {{"method", c->runner_up_method},
                         {"confidence", c->runner_up_confidence},
                         {"pairs", pairs_json(runner)}};
}

}  // namespace

void write_pick_data(const fs::path& file, const InputMesh& source, const InputMesh& target) {
  auto mesh_json = [](const TriangleMesh& m) {
    nlohmann::json positions = nlohmann::json::array(), faces = nlohmann::json::array();
    for (const Vec3& p : m.positions) positions.insert(positions.end(), {p.x(), p.y(), p.z()});
    for (const Face& f : m.faces) faces.insert(faces.end(), {f[0], f[1], f[2]});
    return nlohmann::json{{"positions", positions}, {"faces", faces}};
  };
  nlohmann::json data{{"source", mesh_json(source.mesh)},
                      {"target", mesh_json(target.mesh)},
                      {"source_file", source.file.string()},
                      {"target_file", target.file.string()},
                      {"pairs", nlohmann::json::array()}};
  add_automatic_pairs(data, source, target);
  write_bytes(file, data.dump());
}

std::string save_pairs(const std::string& body, const fs::path& output, const InputMesh& source,
                       const InputMesh& target) {
  const nlohmann::json data = nlohmann::json::parse(body);
  std::ostringstream text;
  text << "# picked with 'metamorph pick' on " << source.file.string() << " and "
       << target.file.string() << "\n# source_index target_index\n";
  int count = 0;
  for (const auto& p : data.at("pairs")) {
    const int s = p.at(0), t = p.at(1);
    if (s < 0 || s >= source.mesh.num_vertices() || t < 0 || t >= target.mesh.num_vertices())
      throw UsageError("a picked vertex is out of range");
    text << s << ' ' << t << '\n';
    ++count;
  }
  write_file_atomically(output, text.str());
  std::cout << "metamorph: saved " << count << " pairs to " << output.string() << std::endl;
  return "saved " + std::to_string(count) + " pairs to " + output.string();
}

}  // namespace metamorph
