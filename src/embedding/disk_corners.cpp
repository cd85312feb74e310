#include "embedding/disk_corners.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "core/errors.h"
#include "core/index_file.h"
#include "embedding/principal_frame.h"

namespace metamorph {
namespace fs = std::filesystem;

std::string describe_pair(int index, const VertexPair& pair) {
  return "pair " + std::to_string(index) + " (" + std::to_string(pair.source) + " " +
         std::to_string(pair.target) + ")";
}

std::vector<VertexPair> read_vertex_pairs(const fs::path& file, int source_vertices,
                                          int target_vertices) {
  std::vector<VertexPair> pairs;
  std::set<int> used_source, used_target;
  read_index_lines(file, [&](int number, const std::vector<std::string>& words) {
    const std::string where = "line " + std::to_string(number) + ": ";
    auto parse = [&](const std::string& s, int limit, const char* which) {
      const std::optional<long long> v = parse_index(s);
      if (!v) throw InputError(file, where + "'" + s + "' is not a vertex index");
      if (*v >= limit)
        throw InputError(file, where + which + " vertex " + s + " does not exist (the mesh has " +
                                   std::to_string(limit) + ")");
      return static_cast<int>(*v);
    };
    if (words.size() != 2) throw InputError(file, where + "expected 'source_index target_index'");
    const VertexPair p{parse(words[0], source_vertices, "source"),
                       parse(words[1], target_vertices, "target")};
    if (!used_source.insert(p.source).second || !used_target.insert(p.target).second)
      throw InputError(file, where + "a vertex appears in two pairs");
    pairs.push_back(p);
  });
  if (pairs.empty()) throw InputError(file, "no vertex pairs in the file");
  return pairs;
}

namespace {

std::vector<int> quarter_corners(const TriangleMesh& mesh, const std::vector<int>& loop) {
  const PrincipalFrame frame = principal_frame(mesh);
  const int n = static_cast<int>(loop.size());
  std::vector<Vec3> local(n);
  Vec3 centroid = Vec3::Zero();
  for (int i = 0; i < n; ++i) centroid += local[i] = frame.to_local(mesh.positions[loop[i]]);
  centroid /= n;
  Vec3 normal = Vec3::Zero();  // Newell's normal of the loop in its own direction
  for (int i = 0; i < n; ++i) normal += local[i].cross(local[(i + 1) % n]);
  normal = normal.norm() > 0 ? Vec3(normal.normalized()) : Vec3::UnitZ();
  // Reference direction: the first principal axis unless the loop faces it, then the second.
  Vec3 axis = std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = (axis - axis.dot(normal) * normal).normalized();
  int start = 0;
  double best = -2.0;
  for (int i = 0; i < n; ++i) {
    const Vec3 d = local[i] - centroid;
    const double c = d.norm() > 0 ? d.normalized().dot(u) : -2.0;
    if (c > best) best = c, start = i;
  }
  std::vector<double> arc{0.0};
  for (int i = 0; i < n; ++i)
    arc.push_back(
        arc.back() +
        (mesh.positions[loop[(start + i + 1) % n]] - mesh.positions[loop[(start + i) % n]]).norm());
  std::vector<int> positions;
  for (int q = 0; q < 4; ++q) {
    const double goal = arc.back() * q / 4.0;
    int pick = static_cast<int>(std::lower_bound(arc.begin(), arc.end() - 1, goal) - arc.begin());
    if (pick > 0 && goal - arc[pick - 1] < arc[pick] - goal) --pick;
    if (!positions.empty()) pick = std::max(pick, positions.back() + 1);
    pick = std::min(pick, n - (4 - q));  // leave room for the remaining corners
    positions.push_back(pick);
  }
  std::vector<int> corners;
  for (int p : positions) corners.push_back(loop[(start + p) % n]);
  return corners;
}

/// Loop index of every vertex of `layout.loop`.
std::vector<int> loop_positions(const BoundaryLayout& layout, int vertex_count) {
  std::vector<int> pos(vertex_count, -1);
  for (int i = 0; i < static_cast<int>(layout.loop.size()); ++i) pos[layout.loop[i]] = i;
  return pos;
}

}  // namespace

std::vector<VertexPair> choose_disk_corners(const TriangleMesh& source,
                                            const std::vector<int>& source_loop,
                                            const TriangleMesh& target,
                                            const std::vector<int>& target_loop) {
  if (source_loop.size() < 4 || target_loop.size() < 4) {
    // Too few boundary vertices for four corners: use three.
    std::vector<VertexPair> pairs;
    for (int i = 0; i < 3; ++i)
      pairs.push_back(
          {source_loop[i * source_loop.size() / 3], target_loop[i * target_loop.size() / 3]});
    return pairs;
  }
  const std::vector<int> s = quarter_corners(source, source_loop);
  const std::vector<int> t = quarter_corners(target, target_loop);
  std::vector<VertexPair> pairs;
  for (int i = 0; i < 4; ++i) pairs.push_back({s[i], t[i]});
  return pairs;
}

DiskCorners prepare_disk_corners(const DiskCornerInput& source, const DiskCornerInput& target,
                                 const std::optional<std::vector<VertexPair>>& pairs,
                                 const fs::path& pairs_file) {
  const std::vector<int>& sloop = source.topology->boundary_loops.at(0);
  const std::vector<int>& tloop = target.topology->boundary_loops.at(0);
  std::vector<VertexPair> corners =
      pairs ? *pairs : choose_disk_corners(*source.mesh, sloop, *target.mesh, tloop);
  if (corners.size() < 3)
    throw InputError(pairs_file, "a disk needs at least 3 corner pairs, the file gives " +
                                     std::to_string(corners.size()));
  std::vector<int> spos(source.mesh->num_vertices(), -1), tpos(target.mesh->num_vertices(), -1);
  for (int i = 0; i < static_cast<int>(sloop.size()); ++i) spos[sloop[i]] = i;
  for (int i = 0; i < static_cast<int>(tloop.size()); ++i) tpos[tloop[i]] = i;
  for (const VertexPair& p : corners) {
    if (spos[p.source] < 0)
      throw InputError(pairs_file, "source vertex " + std::to_string(p.source) +
                                       " is not on the boundary (" +
                                       source.file.filename().string() + ")");
    if (tpos[p.target] < 0)
      throw InputError(pairs_file, "target vertex " + std::to_string(p.target) +
                                       " is not on the boundary (" +
                                       target.file.filename().string() + ")");
  }
  std::sort(corners.begin(), corners.end(), [&](const VertexPair& a, const VertexPair& b) {
    return spos[a.source] < spos[b.source];
  });
  // The target corners must follow the same cyclic order along the target loop.
  const int tn = static_cast<int>(tloop.size());
  int turns = 0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const int a = tpos[corners[i].target], b = tpos[corners[(i + 1) % corners.size()].target];
    turns += (b - a + tn) % tn;
  }
  if (turns != tn)
    throw InputError(pairs_file,
                     "the pairs are not in the same cyclic order along the two boundary loops");

  DiskCorners result;
  for (int round = 0;; ++round) {
    std::vector<int> sc, tc;
    for (const VertexPair& p : corners) sc.push_back(p.source), tc.push_back(p.target);
    result.source_layout = make_boundary_layout(*source.mesh, sloop, sc);
    result.target_layout = make_boundary_layout(*target.mesh, tloop, tc);
    result.corners = corners;
    if (round > 256)
      throw InputError(source.file, "cannot place corners that avoid dividing edges");
    bool changed = false;
    for (int which = 0; which < 2 && !changed; ++which) {
      const DiskCornerInput& x = which == 0 ? source : target;
      const BoundaryLayout& xl = which == 0 ? result.source_layout : result.target_layout;
      const BoundaryLayout& yl = which == 0 ? result.target_layout : result.source_layout;
      const auto dividing = find_dividing_edge(*x.mesh, xl);
      if (!dividing) continue;
      // The side both ends share, and the loop vertices of x strictly between them on it.
      int side = -1;
      for (int s = 0; s < xl.corner_count() && side < 0; ++s)
        if (xl.on_closed_side((*dividing)[0], s) && xl.on_closed_side((*dividing)[1], s)) side = s;
      const std::vector<int> xpos = loop_positions(xl, x.mesh->num_vertices());
      const int n = static_cast<int>(xl.loop.size());
      auto index_on_side = [&](int v) {  // steps along the loop from the side's first corner
        return (xpos[v] - xpos[xl.corner_vertices[side]] + n) % n;
      };
      const int ia = index_on_side((*dividing)[0]), ib = index_on_side((*dividing)[1]);
      const int lo = std::min(ia, ib), hi = std::max(ia, ib);
      const int mid = xl.loop[(xpos[xl.corner_vertices[side]] + (lo + hi) / 2) % n];
      const double param = xl.param_of[mid];
      // Its partner: the vertex of y strictly inside the same side with the closest parameter.
      int partner = -1;
      double best = 2.0;
      for (int v : yl.loop)
        if (yl.side_of[v] == side && yl.corner_index_of[v] < 0 &&
            std::abs(yl.param_of[v] - param) < best)
          best = std::abs(yl.param_of[v] - param), partner = v;
      if (partner < 0)
        throw InputError(x.file,
                         "edge (" + std::to_string((*dividing)[0]) + ", " +
                             std::to_string((*dividing)[1]) +
                             ") joins two vertices of one domain side and the other mesh has no "
                             "boundary vertex on that side to add a corner; give more --pairs");
      const VertexPair added = which == 0 ? VertexPair{mid, partner} : VertexPair{partner, mid};
      corners.insert(corners.begin() + side + 1, added);
      ++result.added_corners;
      changed = true;
    }
    if (!changed) return result;
  }
}

}  // namespace metamorph
