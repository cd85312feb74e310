#include "transform/triangulation.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include "core/errors.h"

namespace metamorph {
namespace {

inline int next3(int i) { return i == 2 ? 0 : i + 1; }
inline int prev3(int i) { return i == 0 ? 2 : i - 1; }

int sign(double x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

/// For exactly collinear a, u, q: does u lie on the ray from a towards q (u != a)?
bool same_direction(const Point2& a, const Point2& u, const Point2& q) {
  return sign(u.x - a.x) == sign(q.x - a.x) && sign(u.y - a.y) == sign(q.y - a.y);
}

/// For exactly collinear a, p, b with p on the ray a->b: is p strictly between a and b?
bool strictly_between(const Point2& a, const Point2& p, const Point2& b) {
  if (a.x != b.x) return (a.x < p.x && p.x < b.x) || (b.x < p.x && p.x < a.x);
  return (a.y < p.y && p.y < b.y) || (b.y < p.y && p.y < a.y);
}

std::string tri_name(int t) { return "triangle " + std::to_string(t); }

}  // namespace

Triangulation::Triangulation(std::vector<Point2> positions, const std::vector<Face>& faces)
    : positions_(std::move(positions)), vertex_triangle_(positions_.size(), -1) {
  triangles_.reserve(faces.size() * 2);
  // Half-edges bucketed by their start vertex (counting sort): the twin of a -> b is found by
  // scanning b's few outgoing half-edges, with no hashing (this runs once per frame builder).
  const int n = static_cast<int>(positions_.size());
  std::vector<int> offset(n + 1, 0);
  for (const Face& f : faces)
    for (int v : f) ++offset[v + 1];
  for (int v = 0; v < n; ++v) offset[v + 1] += offset[v];
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  std::vector<int> corner_code(offset.back());  // tri * 3 + i, the edge (v[i+1], v[i+2])
  for (const Face& f : faces) {
    const int t = allocate_triangle();
    triangles_[t].v = f;
    triangles_[t].n = {-1, -1, -1};
    for (int i = 0; i < 3; ++i) {
      corner_code[fill[f[next3(i)]]++] = t * 3 + i;
      if (vertex_triangle_[f[i]] < 0) ++present_vertices_;
      vertex_triangle_[f[i]] = t;
    }
  }
  auto edge_end = [&](int code) { return triangles_[code / 3].v[prev3(code % 3)]; };
  for (int a = 0; a < n; ++a)
    for (int k = offset[a]; k < offset[a + 1]; ++k) {
      const int code = corner_code[k], b = edge_end(code);
      for (int j = offset[a]; j < k; ++j)
        if (edge_end(corner_code[j]) == b)
          throw InternalError("triangulation input repeats a directed edge");
      if (b < a) continue;  // each pair once, from its smaller end
      for (int j = offset[b]; j < offset[b + 1]; ++j)
        if (edge_end(corner_code[j]) == a) {
          const int twin = corner_code[j];
          triangles_[code / 3].n[code % 3] = twin / 3;
          triangles_[twin / 3].n[twin % 3] = code / 3;
          break;
        }
    }
}

int Triangulation::allocate_triangle() {
  ++alive_triangles_;
  if (!free_triangles_.empty()) {
    const int t = free_triangles_.back();
    free_triangles_.pop_back();
    alive_[t] = 1;
    return t;
  }
  triangles_.push_back({});
  alive_.push_back(1);
  return static_cast<int>(triangles_.size()) - 1;
}

void Triangulation::star(int v, std::vector<Corner>& out) const {
  out.clear();
  const int t0 = vertex_triangle_[v];
  if (t0 < 0) return;
  auto corner_of = [&](int t) {
    const auto& tv = triangles_[t].v;
    return Corner{t, tv[0] == v ? 0 : (tv[1] == v ? 1 : 2)};
  };
  // Rewind clockwise to the first triangle of the fan (or all the way round).
  Corner c = corner_of(t0);
  for (;;) {
    // Triangle (v, u, w) counter-clockwise: its clockwise neighbour around v shares edge (v, u),
    // which is opposite w = v[i+2].
    const int prev = triangles_[c.tri].n[prev3(c.i)];
    if (prev < 0 || prev == t0) break;
    c = corner_of(prev);
  }
  const int first = c.tri;
  for (;;) {
    out.push_back(c);
    // Counter-clockwise neighbour shares edge (v, w), opposite u = v[i+1].
    const int next = triangles_[c.tri].n[next3(c.i)];
    if (next < 0 || next == first) break;
    c = corner_of(next);
    if (out.size() > triangles_.size()) throw InternalError("vertex star does not close");
  }
}

bool Triangulation::is_boundary_vertex(int v) const {
  thread_local std::vector<Corner> fan;
  star(v, fan);
  return is_open_fan(fan);
}

std::optional<Triangulation::EdgeRef> Triangulation::find_edge(int a, int b) const {
  // Rotate around a without materializing its star: counter-clockwise from any incident
  // triangle, then clockwise if the fan hit the boundary.
  const int t0 = vertex_triangle_[a];
  if (t0 < 0) return std::nullopt;
  auto check = [&](int t, int& i, std::optional<EdgeRef>& found) {
    const Triangle& tr = triangles_[t];
    i = tr.v[0] == a ? 0 : (tr.v[1] == a ? 1 : 2);
    if (tr.v[next3(i)] == b)
      found = EdgeRef{t, prev3(i)};  // edge (a, b) opposite v[i+2]
    else if (tr.v[prev3(i)] == b)
      found = EdgeRef{t, next3(i)};  // edge (b, a) opposite v[i+1]
  };
  std::optional<EdgeRef> found;
  int i = 0;
  int t = t0;
  for (std::size_t guard = 0; guard <= triangles_.size(); ++guard) {
    check(t, i, found);
    if (found) return found;
    t = triangles_[t].n[next3(i)];  // counter-clockwise neighbour around a
    if (t == t0) return std::nullopt;
    if (t < 0) break;
  }
  t = t0;
  check(t, i, found);
  for (std::size_t guard = 0; guard <= triangles_.size(); ++guard) {
    t = triangles_[t].n[prev3(i)];  // clockwise neighbour around a
    if (t < 0) return std::nullopt;
    check(t, i, found);
    if (found) return found;
  }
  throw InternalError("find_edge: vertex star does not close");
}

void Triangulation::replace(std::span<const int> old_tris, std::span<const Face> new_tris,
                            std::vector<int>* new_ids) {
  struct Border {
    int a, b, outside;
  };
  thread_local std::vector<Border> border;
  thread_local std::vector<int> ids;
  border.clear();
  ids.clear();
  auto is_old = [&](int t) {
    return std::find(old_tris.begin(), old_tris.end(), t) != old_tris.end();
  };
  for (int t : old_tris) {
    if (t < 0 || t >= static_cast<int>(alive_.size()) || !alive_[t])
      throw InternalError("replace() of a dead or unknown triangle " + std::to_string(t));
    const Triangle& tr = triangles_[t];
    for (int i = 0; i < 3; ++i)
      if (tr.n[i] < 0 || !is_old(tr.n[i]))
        border.push_back({tr.v[next3(i)], tr.v[prev3(i)], tr.n[i]});
    for (int v : tr.v) {
      if (vertex_triangle_[v] >= 0) --present_vertices_;
      vertex_triangle_[v] = -1;
    }
  }
  for (int t : old_tris) {
    alive_[t] = 0;
    --alive_triangles_;
    free_triangles_.push_back(t);
  }
  for (const Face& f : new_tris) {
    const int t = allocate_triangle();
    triangles_[t].v = f;
    triangles_[t].n = {-2, -2, -2};
    ids.push_back(t);
  }
  for (std::size_t k = 0; k < ids.size(); ++k) {
    Triangle& tr = triangles_[ids[k]];
    for (int i = 0; i < 3; ++i) {
      if (tr.n[i] != -2) continue;
      const int a = tr.v[next3(i)], b = tr.v[prev3(i)];
      bool linked = false;
      for (const Border& e : border)
        if (e.a == a && e.b == b) {
          tr.n[i] = e.outside;
          if (e.outside >= 0) {
            Triangle& out = triangles_[e.outside];
            for (int j = 0; j < 3; ++j)
              if (out.v[next3(j)] == b && out.v[prev3(j)] == a) out.n[j] = ids[k];
          }
          linked = true;
          break;
        }
      if (linked) continue;
      for (std::size_t m = 0; m < ids.size() && !linked; ++m) {
        if (m == k) continue;
        Triangle& other = triangles_[ids[m]];
        for (int j = 0; j < 3; ++j)
          if (other.v[next3(j)] == b && other.v[prev3(j)] == a) {
            tr.n[i] = ids[m];
            other.n[j] = ids[k];
            linked = true;
            break;
          }
      }
      // An edge that neither borders the old region nor pairs with a new triangle is a new
      // domain-boundary edge; that is only possible where the old region touched the boundary
      // (VRO of a boundary vertex, VSO on a boundary edge).
      if (!linked) {
        const bool region_on_boundary = std::any_of(border.begin(), border.end(),
                                                    [](const Border& e) { return e.outside < 0; });
        if (!region_on_boundary)
          throw InternalError("replace(): new triangles do not tile the old region");
        tr.n[i] = -1;
      }
    }
    for (int v : tr.v) {
      if (vertex_triangle_[v] < 0) ++present_vertices_;
      vertex_triangle_[v] = ids[k];
    }
  }
  // Vertices on the region's border that no new triangle touches keep an outside triangle.
  for (const Border& e : border) {
    if (e.outside < 0) continue;
    for (int v : {e.a, e.b})
      if (vertex_triangle_[v] < 0) {
        vertex_triangle_[v] = e.outside;
        ++present_vertices_;
      }
  }
  if (new_ids) *new_ids = ids;
}

Triangulation::Quad Triangulation::quad(EdgeRef e) const {
  const Triangle& t = triangles_[e.tri];
  Quad quad{t.v[e.i], t.v[next3(e.i)], -1, t.v[prev3(e.i)], e.tri, t.n[e.i]};
  if (quad.other >= 0)
    for (int v : triangles_[quad.other].v)
      if (v != quad.p && v != quad.q) quad.y = v;
  return quad;
}

bool Triangulation::is_flip_ok(EdgeRef e) const {
  const Quad k = quad(e);
  if (k.other < 0) return false;
  return orient2d(positions_[k.x], positions_[k.p], positions_[k.y]) > 0 &&
         orient2d(positions_[k.x], positions_[k.y], positions_[k.q]) > 0;
}

std::array<int, 2> Triangulation::flip(EdgeRef e, std::vector<int>* new_ids) {
  // replace({tri, other}, {(x, p, y), (x, y, q)})'s state, written directly: replace frees tri,
  // then other, and allocates from the free list's back, so (x, p, y) gets other's id and
  // (x, y, q) tri's; a vertex's incident triangle is its last new one. Test: FlipIsReplace.
  const Quad k = quad(e);
  if (k.other < 0) throw InternalError("flip() of a boundary edge");
  const Triangle a = triangles_[k.tri], b = triangles_[k.other];  // (x, p, q) from corner e.i
  const int j = b.v[0] == k.y ? 0 : (b.v[1] == k.y ? 1 : 2);      // (y, q, p) from corner j
  const int n_qx = a.n[next3(e.i)], n_xp = a.n[prev3(e.i)], n_py = b.n[next3(j)],
            n_yq = b.n[prev3(j)];
  triangles_[k.other] = {{k.x, k.p, k.y}, {n_py, k.tri, n_xp}};
  triangles_[k.tri] = {{k.x, k.y, k.q}, {n_yq, n_qx, k.other}};
  // Outside triangles across the sides that changed owner point back at the new one:
  auto relink = [&](int outside, int from, int to, int id) {
    for (int i = 0; outside >= 0 && i < 3; ++i)
      if (triangles_[outside].v[next3(i)] == from && triangles_[outside].v[prev3(i)] == to)
        triangles_[outside].n[i] = id;
  };
  relink(n_xp, k.p, k.x, k.other);
  relink(n_yq, k.q, k.y, k.tri);
  vertex_triangle_[k.x] = vertex_triangle_[k.y] = vertex_triangle_[k.q] = k.tri;
  vertex_triangle_[k.p] = k.other;
  if (new_ids) *new_ids = {k.other, k.tri};
  return {k.x, k.y};
}

Triangulation::Corner Triangulation::walk_start_corner(int a, const Point2& q,
                                                       int& ray_vertex) const {
  // The triangle around a whose wedge holds the direction a->q, or a vertex on that ray.
  thread_local std::vector<Corner> fan;
  star(a, fan);
  const Point2& pa = positions_[a];
  ray_vertex = -1;
  for (const Corner& c : fan) {
    const Triangle& t = triangles_[c.tri];
    const int u = t.v[next3(c.i)], w = t.v[prev3(c.i)];
    const int ou = orient2d(pa, positions_[u], q);
    if (ou == 0 && same_direction(pa, positions_[u], q)) {
      ray_vertex = u;
      return {};
    }
    const int ow = orient2d(pa, positions_[w], q);
    if (ow == 0 && same_direction(pa, positions_[w], q)) {
      ray_vertex = w;
      return {};
    }
    if (ou > 0 && ow < 0) return c;
  }
  throw InternalError("walk: no triangle around vertex " + std::to_string(a) +
                      " faces the query point (point outside the domain?)");
}

Triangulation::Location Triangulation::locate(const Point2& q, int start) const {
  int a = start;
  for (int restarts = 0;; ++restarts) {
    if (restarts > static_cast<int>(positions_.size()) + 8)
      throw InternalError("walk does not terminate");
    const Point2& pa = positions_[a];
    if (pa == q) return {Location::Kind::on_vertex, vertex_triangle_[a], -1, a};
    int ray_vertex = -1;
    const Corner start_corner = walk_start_corner(a, q, ray_vertex);
    if (start_corner.tri < 0) {
      const Point2& pu = positions_[ray_vertex];
      if (pu == q) return {Location::Kind::on_vertex, vertex_triangle_[ray_vertex], -1, ray_vertex};
      if (strictly_between(pa, q, pu)) {
        const auto e = find_edge(a, ray_vertex);
        return {Location::Kind::on_edge, e->tri, e->i, -1};
      }
      a = ray_vertex;
      continue;
    }
    int tri = start_corner.tri;
    const int ci = start_corner.i;
    int u = triangles_[tri].v[next3(ci)], w = triangles_[tri].v[prev3(ci)];
    int entry = ci;  // local index in `tri` of the edge (u, w)
    bool restarted = false;
    for (std::size_t steps = 0; steps <= triangles_.size() + 1; ++steps) {
      const int o = orient2d(positions_[u], positions_[w], q);
      if (o > 0) return {Location::Kind::in_face, tri, -1, -1};
      if (o == 0) return {Location::Kind::on_edge, tri, entry, -1};
      const int nt = triangles_[tri].n[entry];
      if (nt < 0) throw InternalError("walk left the domain");
      const Triangle& T = triangles_[nt];
      int x = -1;
      for (int j = 0; j < 3; ++j)
        if (T.v[j] != u && T.v[j] != w) x = T.v[j];
      const Point2& px = positions_[x];
      if (px == q) return {Location::Kind::on_vertex, nt, -1, x};
      const int o_ux = orient2d(positions_[u], px, q);
      const int o_xw = orient2d(px, positions_[w], q);
      // T is (w, u, x) counter-clockwise; the edge (u, x) is opposite w, (x, w) opposite u.
      int iu = -1, iw = -1;
      for (int j = 0; j < 3; ++j) {
        if (T.v[j] == u) iu = j;
        if (T.v[j] == w) iw = j;
      }
      if (o_ux >= 0 && o_xw >= 0) {
        if (o_ux > 0 && o_xw > 0) return {Location::Kind::in_face, nt, -1, -1};
        if (o_ux == 0) return {Location::Kind::on_edge, nt, iw, -1};
        return {Location::Kind::on_edge, nt, iu, -1};
      }
      const int side = orient2d(pa, q, px);
      if (side == 0) {
        a = x;  // the walk passes exactly through x: continue from there
        restarted = true;
        break;
      }
      tri = nt;
      if (side > 0) {  // x left of a->q: leave through (u, x)
        w = x;
        entry = iw;
      } else {  // leave through (x, w)
        u = x;
        entry = iu;
      }
    }
    if (!restarted) throw InternalError("walk exceeded the triangle count");
  }
}

Triangulation::Trace Triangulation::trace_segment(int a, int b) const {
  Trace trace;
  const Point2& pa = positions_[a];
  const Point2& q = positions_[b];
  int ray_vertex = -1;
  const Corner start_corner = walk_start_corner(a, q, ray_vertex);
  if (start_corner.tri < 0) {
    if (ray_vertex == b)
      trace.edge_exists = true;
    else
      trace.vertex_on_segment = ray_vertex;
    return trace;
  }
  int tri = start_corner.tri;
  const int ci = start_corner.i;
  int u = triangles_[tri].v[next3(ci)], w = triangles_[tri].v[prev3(ci)];
  int entry = ci;
  for (std::size_t steps = 0; steps <= triangles_.size() + 1; ++steps) {
    trace.crossed.push_back({u, w});
    const int nt = triangles_[tri].n[entry];
    if (nt < 0) throw InternalError("segment trace left the domain");
    const Triangle& T = triangles_[nt];
    int x = -1, iu = -1, iw = -1;
    for (int j = 0; j < 3; ++j) {
      if (T.v[j] == u)
        iu = j;
      else if (T.v[j] == w)
        iw = j;
      else
        x = T.v[j];
    }
    if (x == b) return trace;
    const int side = orient2d(pa, q, positions_[x]);
    if (side == 0) {
      trace.vertex_on_segment = x;
      return trace;
    }
    tri = nt;
    if (side > 0) {
      w = x;
      entry = iw;
    } else {
      u = x;
      entry = iu;
    }
  }
  throw InternalError("segment trace exceeded the triangle count");
}

void Triangulation::check_local(std::span<const int> tris) const {
  for (int t : tris) {
    if (!alive_[t]) continue;
    const Triangle& tr = triangles_[t];
    if (orient2d(positions_[tr.v[0]], positions_[tr.v[1]], positions_[tr.v[2]]) <= 0)
      throw InternalError(tri_name(t) + " is not strictly counter-clockwise (fold-over)");
    for (int i = 0; i < 3; ++i) {
      if (vertex_triangle_[tr.v[i]] < 0 || !alive_[vertex_triangle_[tr.v[i]]])
        throw InternalError("vertex " + std::to_string(tr.v[i]) +
                            " has no valid incident triangle");
      const Triangle& vt = triangles_[vertex_triangle_[tr.v[i]]];
      if (vt.v[0] != tr.v[i] && vt.v[1] != tr.v[i] && vt.v[2] != tr.v[i])
        throw InternalError("vertex " + std::to_string(tr.v[i]) +
                            " points to a triangle without it");
      const int nb = tr.n[i];
      if (nb < 0) continue;
      if (!alive_[nb]) throw InternalError(tri_name(t) + " has a dead neighbour");
      const Triangle& o = triangles_[nb];
      const int a = tr.v[next3(i)], b = tr.v[prev3(i)];
      bool found = false;
      for (int j = 0; j < 3; ++j)
        if (o.v[next3(j)] == b && o.v[prev3(j)] == a && o.n[j] == t) found = true;
      if (!found)
        throw InternalError(tri_name(t) + " and " + tri_name(nb) +
                            " disagree on their shared edge");
    }
  }
}

void Triangulation::check_consistency() const {
  std::vector<int> all;
  std::vector<int> incidences(positions_.size(), 0);
  long long boundary_edges = 0;
  for (int t = 0; t < static_cast<int>(triangles_.size()); ++t) {
    if (!alive_[t]) continue;
    all.push_back(t);
    for (int i = 0; i < 3; ++i) {
      ++incidences[triangles_[t].v[i]];
      if (triangles_[t].n[i] < 0) ++boundary_edges;
    }
  }
  check_local(all);
  std::vector<Corner> fan;
  int present = 0;
  for (int v = 0; v < static_cast<int>(positions_.size()); ++v) {
    if (vertex_triangle_[v] < 0) {
      if (incidences[v] != 0)
        throw InternalError("vertex " + std::to_string(v) + " is in triangles but marked absent");
      continue;
    }
    ++present;
    star(v, fan);
    if (static_cast<int>(fan.size()) != incidences[v])
      throw InternalError("vertex " + std::to_string(v) + " is non-manifold (star is not one fan)");
  }
  if (present != present_vertices_) throw InternalError("present vertex count is out of date");
  const long long faces = static_cast<long long>(all.size());
  const long long edges = (3 * faces + boundary_edges) / 2;
  if (present - edges + faces != 1)
    throw InternalError("triangulation is not a disk (Euler characteristic)");
}

std::vector<Face> Triangulation::faces() const {
  std::vector<Face> out;
  out.reserve(alive_triangles_);
  for (int t = 0; t < static_cast<int>(triangles_.size()); ++t)
    if (alive_[t]) out.push_back(triangles_[t].v);
  return out;
}

}  // namespace metamorph
