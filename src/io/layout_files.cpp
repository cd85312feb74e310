#include "io/layout_files.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "core/errors.h"
#include "io/index_file.h"
#include "io/mesh_io.h"

namespace metamorph {
namespace fs = std::filesystem;
namespace {

/// A well-separated colour per patch: golden-ratio hue steps at full saturation.
std::array<int, 3> patch_colour(int patch) {
  const double h = std::fmod(patch * 0.618033988749895, 1.0) * 6.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = 1, g = x;
      break;
    case 1:
      r = x, g = 1;
      break;
    case 2:
      g = 1, b = x;
      break;
    case 3:
      g = x, b = 1;
      break;
    case 4:
      r = x, b = 1;
      break;
    default:
      r = 1, b = x;
      break;
  }
  auto byte = [](double c) { return static_cast<int>(std::lround(40 + 200 * c)); };
  return {byte(r), byte(g), byte(b)};
}

// close() flushes: a full disk shows up here, not silently in the destructor.
void check(std::ofstream& out, const fs::path& file) {
  out.close();
  if (!out) throw InputError(file, "write failed");
}

void write_patch_ply(const fs::path& file, const TriangleMesh& mesh,
                     const std::vector<int>& face_patch) {
  std::ofstream out(file);
  out << "ply\nformat ascii 1.0\ncomment metamorph patch layout\nelement vertex "
      << mesh.num_vertices() << "\nproperty double x\nproperty double y\nproperty double z\n"
      << "element face " << mesh.num_faces()
      << "\nproperty list uchar int vertex_indices\nproperty int patch\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  for (const Vec3& p : mesh.positions)
    out << format_double(p.x()) << ' ' << format_double(p.y()) << ' ' << format_double(p.z())
        << '\n';
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto c = patch_colour(face_patch[f]);
    out << "3 " << mesh.faces[f][0] << ' ' << mesh.faces[f][1] << ' ' << mesh.faces[f][2] << ' '
        << face_patch[f] << ' ' << c[0] << ' ' << c[1] << ' ' << c[2] << '\n';
  }
  check(out, file);
}

void write_patch_obj(const fs::path& file, const TriangleMesh& mesh,
                     const std::vector<int>& face_patch, int patches) {
  const fs::path mtl = fs::path(file).replace_extension(".mtl");
  {
    std::ofstream out(mtl);
    for (int p = 0; p < patches; ++p) {
      const auto c = patch_colour(p);
      out << "newmtl patch_" << p << "\nKd " << c[0] / 255.0 << ' ' << c[1] / 255.0 << ' '
          << c[2] / 255.0 << "\n\n";
    }
    check(out, mtl);
  }
  std::ofstream out(file);
  out << "mtllib " << mtl.filename().string() << '\n';
  for (const Vec3& p : mesh.positions)
    out << "v " << format_double(p.x()) << ' ' << format_double(p.y()) << ' '
        << format_double(p.z()) << '\n';
  for (int p = 0; p < patches; ++p) {
    out << "g patch_" << p << "\nusemtl patch_" << p << '\n';
    for (int f = 0; f < mesh.num_faces(); ++f)
      if (face_patch[f] == p)
        out << "f " << mesh.faces[f][0] + 1 << ' ' << mesh.faces[f][1] + 1 << ' '
            << mesh.faces[f][2] + 1 << '\n';
  }
  check(out, file);
}

void write_paths_obj(const fs::path& file, const TriangleMesh& mesh,
                     const std::vector<std::vector<int>>& paths,
                     const std::vector<std::array<int, 2>>& edges) {
  std::ofstream out(file);
  out << "# layout paths: one polyline per layout edge (pair indices in the group name)\n";
  int next = 1;
  for (std::size_t e = 0; e < paths.size(); ++e) {
    out << "g path_" << edges[e][0] << '_' << edges[e][1] << '\n';
    for (int v : paths[e]) {
      const Vec3& p = mesh.positions[v];
      out << "v " << format_double(p.x()) << ' ' << format_double(p.y()) << ' '
          << format_double(p.z()) << '\n';
    }
    out << 'l';
    for (std::size_t i = 0; i < paths[e].size(); ++i) out << ' ' << next++;
    out << '\n';
  }
  check(out, file);
}

}  // namespace

void write_layout_files(const fs::path& folder, const PatchLayout& layout,
                        const TriangleMesh& source, const TriangleMesh& target) {
  const int patches = static_cast<int>(layout.patches.size());
  write_patch_ply(folder / "source_patches.ply", source, layout.source_face_patch);
  write_patch_ply(folder / "target_patches.ply", target, layout.target_face_patch);
  write_patch_obj(folder / "source_patches.obj", source, layout.source_face_patch, patches);
  write_patch_obj(folder / "target_patches.obj", target, layout.target_face_patch, patches);
  write_paths_obj(folder / "source_paths.obj", source, layout.source_paths, layout.edges);
  write_paths_obj(folder / "target_paths.obj", target, layout.target_paths, layout.edges);
  {
    const fs::path file = folder / "layout.txt";
    std::ofstream out(file);
    // A genus-g pair cut into one 4g-gon disk has one patch whose corners are all the base.
    const bool one_disk =
        layout.patches.size() == 1 && layout.patches[0][0] == layout.patches[0][1];
    // Its loops join pair 0 to itself; with boundary loops, an arc joins pair 0 to each hole's
    // pair and the hole's rim joins that pair to itself.
    const auto loops = std::count_if(layout.edges.begin(), layout.edges.end(),
                                     [](const auto& e) { return e[0] == 0 && e[1] == 0; });
    const auto holes = static_cast<std::ptrdiff_t>(layout.features.size()) - 1;
    if (one_disk && holes == 0)
      out << "# one 4g-gon disk patch: the surface cut along the " << loops
          << " loops through pair 0 (source_paths.obj); --layout is for genus-0 meshes\n";
    else if (one_disk)
      out << "# one disk patch (a 4g-gon with 3 sides per hole): the surface cut along the "
          << loops << " loops through pair 0 and " << holes
          << " arcs from it to pairs 1.. on the boundary loops (source_paths.obj: loops, arcs, "
             "then the boundary loops); --layout is for genus-0 meshes\n";
    else
      out << "# patch triangles as pair indices (counter-clockwise seen from outside); "
             "metamorph morph --layout accepts this file (genus-0 meshes)\n";
    for (const auto& t : layout.patches)
      if (!one_disk) out << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    out << "# features (pair index: source target)\n";
    for (std::size_t f = 0; f < layout.features.size(); ++f)
      out << "# " << f << ": " << layout.features[f].source << ' ' << layout.features[f].target
          << '\n';
    check(out, file);
  }
  {
    const fs::path file = folder / "pairs.txt";
    std::ofstream out(file);
    out << "# the layout's features as a --pairs file (source_index target_index)\n";
    for (const VertexPair& p : layout.features) out << p.source << ' ' << p.target << '\n';
    check(out, file);
  }
}

std::vector<std::array<int, 3>> read_layout_triangles(const fs::path& file, int feature_count) {
  std::vector<std::array<int, 3>> out;
  read_index_lines(file, [&](int number, const std::vector<std::string>& words) {
    const std::string where = "line " + std::to_string(number) + ": ";
    if (words.size() != 3) throw InputError(file, where + "expected three pair indices 'a b c'");
    std::array<int, 3> t{};
    for (int i = 0; i < 3; ++i) {
      const std::optional<long long> v = parse_index(words[i]);
      if (!v || *v >= feature_count)
        throw InputError(file, where + "'" + words[i] + "' is not a pair index (0.." +
                                   std::to_string(feature_count - 1) + ")");
      t[i] = static_cast<int>(*v);
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InputError(file, where + "a triangle repeats a pair");
    out.push_back(t);
  });
  if (out.empty()) throw InputError(file, "no layout triangles in the file");
  return out;
}

}  // namespace metamorph
