// Over 500 lines: one format's writer and its checked reader, field by field in file order, so
// that docs/morph-file.md reads side by side with them (the byte level is frames/morph_bytes.h).
#include "frames/morph_file.h"

#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "core/errors.h"
#include "core/output_files.h"
#include "frames/morph_bytes.h"
#include "frames/morph_replay_check.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace fs = std::filesystem;
namespace {

using morph_bytes::checksum;
using morph_bytes::Reader;
using morph_bytes::Writer;

constexpr char kMagic[8] = {'M', 'E', 'T', 'A', 'M', 'O', 'R', 'F'};
// Versions 2 and 3: magic, u32 version, u64 size of the image (of version 1 or 3), then that
// image as one zstd frame.
constexpr std::size_t kCompressedHeader = sizeof kMagic + 4 + 8;
// Level 1: the fastest; on the shared pairs it is already 6.4-7.6x smaller than the frames (level
// 3 gains 7 % in size for 40 % more time, and the job waits for it).
constexpr int kZstdLevel = 1;

void write_problem(Writer& w, const PatchMorph& patch) {
  const MorphProblem& p = patch.problem;
  w.put_count(p.vertices.size());
  for (std::size_t v = 0; v < p.vertices.size(); ++v) {
    const MorphVertex& mv = p.vertices[v];
    w.put(static_cast<std::int32_t>(patch.global_ids[v]));
    w.put(mv.domain.x);
    w.put(mv.domain.y);
    w.put(static_cast<std::int32_t>(mv.source_index));
    w.put(static_cast<std::int32_t>(mv.target_index));
  }
  w.put(static_cast<std::int32_t>(p.source_vertex_count));
  w.put(static_cast<std::int32_t>(p.target_vertex_count));
  w.put(static_cast<std::int32_t>(p.matched_vertices));
  w.put_faces(p.source_faces);
  // Source edges with their dissolve stamps (the second pass may not swap a protected one).
  const TriangleMesh connectivity{std::vector<Vec3>(p.vertices.size()), p.source_faces};
  const std::vector<std::array<int, 2>> source_edges = unique_edges(connectivity);
  w.put_count(source_edges.size());
  for (const auto& [a, b] : source_edges) {
    w.put(static_cast<std::int32_t>(a));
    w.put(static_cast<std::int32_t>(b));
    w.put(p.dissolve_stamp(a, b));
  }
  w.put_count(p.target_edges.size());
  for (std::size_t e = 0; e < p.target_edges.size(); ++e) {
    w.put(static_cast<std::int32_t>(p.target_edges[e][0]));
    w.put(static_cast<std::int32_t>(p.target_edges[e][1]));
    w.put(p.target_edge_creation[e]);
  }
  const OperationLog& log = patch.transformation.log;
  w.put_count(log.size());
  for (std::size_t i = 0; i < log.size(); ++i) {
    const OperationLog::Entry& e = log.entry(i);
    w.put(e.time);
    w.put(static_cast<std::uint8_t>(e.kind));
    w.put(static_cast<std::int32_t>(e.vertex));
    w.put_count(log.removed(i).size());
    for (int t : log.removed(i)) w.put(static_cast<std::int32_t>(t));
    w.put_faces(log.added(i));
  }
}

}  // namespace

Frame LoadedMorph::frame_at(double t) const {
  SurfaceFrameBuilder builder(morph, {.second_pass = options.second_pass,
                                      .second_pass_criterion = options.second_pass_criterion,
                                      .flat_overlay_swaps = options.version >= 6,
                                      .geomorph = options.geomorph ? &glides : nullptr,
                                      .trajectories = trajectories.get(),
                                      .relax_folds = options.relax_folds});
  return builder.frame_at(t);
}

namespace {

/// Image version 4's last section: per patch its overlay glides (docs/morph-file.md).
void write_overlays(Writer& w, const std::vector<OverlayGlides>& patches, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    static const OverlayGlides none;
    const OverlayGlides& o = i < patches.size() ? patches[i] : none;
    w.put_count(o.glides.size());
    for (const OverlayGlide& g : o.glides) {
      w.put(g.begin);
      w.put(g.end);
      w.put_count(g.old_count);
      for (int tri : o.old_of(g)) w.put(static_cast<std::int32_t>(tri));
      w.put_count(g.point_count);
      for (const OverlayPoint& p : o.points_of(g)) {
        w.put(static_cast<std::int32_t>(p.vertex));
        w.put(p.old_terms);
        w.put(p.new_terms);
        for (const auto terms : {o.old_terms(p), o.new_terms(p)})
          for (const OverlayTerm& t : terms) {
            w.put(static_cast<std::int32_t>(t.vertex));
            w.put(t.weight);
          }
      }
      w.put_faces(o.faces_of(g));
    }
  }
}

/// The version of the image written for `options.version` (docs/morph-file.md, Versions): 1 for
/// versions 1 and 2; 3; 4 (version 3 with flags bit 3 for the overlay glides' section, and the
/// interpolation field may say arap); 5 (version 4's layout) for every arap morph, whose carrier
/// orients chords by the target surface since then. An arap morph is always written as 5, so a
/// metamorph that would make other frames from it refuses the file by its version.
std::uint32_t image_version(const SurfaceMorph& morph, const MorphFileOptions& options) {
  const bool arap = morph.motion->interpolation == Interpolation::arap;
  if (options.version >= 6) return 6;
  if (arap || options.version >= 5) return 5;
  if (options.version >= 4) return 4;
  return options.version >= 3 ? 3 : 1;
}

/// The image of a morph (what versions 2 to 4 compress): version 1, 3 with the second-pass
/// criterion in flags bit 2, or 4 with the overlay glides (flags bit 3, a last section).
std::vector<char> morph_image(const SurfaceMorph& morph, const MorphFileOptions& options,
                              const SurfaceGeomorph* glides) {
  Writer w;
  for (char c : kMagic) w.put(c);
  const std::uint32_t version = image_version(morph, options);
  w.put(version);
  const bool by_angle = options.second_pass_criterion == SecondPassCriterion::smallest_angle;
  // Flags bit 3: the overlay glides' section (none for a morph made without them: its anchors
  // are the vertex glides' own, as in version 3).
  std::optional<SurfaceGeomorph> computed;
  if (version >= 4 && options.geomorph && !glides)
    glides = &computed.emplace(compute_geomorphs(morph, {.window = options.geomorph_window}));
  const bool overlays = version >= 4 && options.geomorph && !glides->overlays.empty();
  w.put(static_cast<std::uint32_t>((options.second_pass ? 1u : 0u) | (options.geomorph ? 2u : 0u) |
                                   (by_angle ? 4u : 0u) | (overlays ? 8u : 0u) |
                                   (options.relax_folds ? 16u : 0u)));
  w.put(options.geomorph_window);
  const MotionPlan& motion = *morph.motion;
  w.put(static_cast<std::uint32_t>(motion.interpolation));
  w.put_vec3(motion.source_placement.center);
  w.put(motion.source_placement.size);
  w.put_vec3(motion.target_placement.center);
  w.put(motion.target_placement.size);
  w.put(motion.rotation.w());
  w.put(motion.rotation.x());
  w.put(motion.rotation.y());
  w.put(motion.rotation.z());
  w.put(static_cast<std::int32_t>(morph.source_vertex_count));
  w.put(static_cast<std::int32_t>(morph.target_vertex_count));
  w.put(static_cast<std::int32_t>(morph.matched_vertices));
  w.put_count(morph.vertices.size());
  for (const MorphVertex& v : morph.vertices) {
    w.put_vec3(v.source);
    w.put_vec3(v.target);
    w.put(static_cast<std::int32_t>(v.source_index));
    w.put(static_cast<std::int32_t>(v.target_index));
    w.put(v.insertion);
    w.put(v.removal);
  }
  for (const std::optional<TriangleMesh>* end : {&morph.source_mesh, &morph.target_mesh}) {
    w.put(static_cast<std::uint8_t>(end->has_value()));
    if (*end) w.put_mesh(**end);
  }
  w.put_count(morph.patches.size());
  for (const PatchMorph& patch : morph.patches) write_problem(w, patch);
  if (overlays) write_overlays(w, glides->overlays, morph.patches.size());
  std::vector<char>& bytes = w.bytes();
  const std::uint64_t sum = checksum(bytes.data(), bytes.size());
  const auto* p = reinterpret_cast<const char*>(&sum);
  bytes.insert(bytes.end(), p, p + sizeof sum);
  return std::move(bytes);
}

/// Versions 2 and 3: the header, then the image as one zstd frame with its content size and
/// zstd's own checksum (a damaged frame is found before the image's checksum is even computed).
std::vector<char> compress_image(const std::vector<char>& image, std::uint32_t version) {
  Writer header;
  for (char c : kMagic) header.put(c);
  header.put(version);
  header.put(static_cast<std::uint64_t>(image.size()));
  std::vector<char> out = std::move(header.bytes());
  out.resize(kCompressedHeader + ZSTD_compressBound(image.size()));
  ZSTD_CCtx* context = ZSTD_createCCtx();
  if (context == nullptr) throw std::bad_alloc();
  ZSTD_CCtx_setParameter(context, ZSTD_c_compressionLevel, kZstdLevel);
  ZSTD_CCtx_setParameter(context, ZSTD_c_checksumFlag, 1);
  const std::size_t size =
      ZSTD_compress2(context, out.data() + kCompressedHeader, out.size() - kCompressedHeader,
                     image.data(), image.size());
  ZSTD_freeCCtx(context);
  // With a buffer of ZSTD_compressBound bytes compression cannot fail but for lack of memory.
  if (ZSTD_isError(size)) throw std::bad_alloc();
  out.resize(kCompressedHeader + size);
  return out;
}

}  // namespace

void write_morph_file(const fs::path& file, const SurfaceMorph& morph,
                      const MorphFileOptions& options, const SurfaceGeomorph* glides) {
  if (options.version < 3 && options.second_pass_criterion == SecondPassCriterion::smallest_angle)
    throw UsageError("morph file version " + std::to_string(options.version) +
                     " holds only the aspect-ratio second pass");
  const bool arap = morph.motion->interpolation == Interpolation::arap;
  if (arap && options.version < 3)
    throw UsageError("morph file version " + std::to_string(options.version) +
                     " cannot hold arap trajectories (version 5 does)");
  std::vector<char> bytes = morph_image(morph, options, glides);
  // The file's version: 2 compresses a version-1 image, 3 to 6 one of their own version.
  if (options.version >= 2)
    bytes = compress_image(bytes, std::max(options.version, image_version(morph, options)));
  // Atomic: a temporary sibling, renamed over the file only when completely written.
  write_file_atomically(file, std::string_view(bytes.data(), bytes.size()));
}

namespace {

/// The image inside a version-2 or -3 file.
/// \throw InputError naming `file` when the zstd frame is damaged, cut short or of another size
std::vector<char> decompress_image(const fs::path& file, const std::vector<char>& bytes) {
  std::uint64_t size = 0;
  std::memcpy(&size, bytes.data() + sizeof kMagic + 4, sizeof size);
  const char* frame = bytes.data() + kCompressedHeader;
  const std::size_t frame_bytes = bytes.size() - kCompressedHeader;
  // A damaged header could claim any size (and make us allocate it): the image must be the
  // frame's own content size, and no morph image compresses 100-fold (doubles and indices; the
  // shared pairs: 1.8-2.3-fold). zstd's "unknown" and "error" sizes fail the second test.
  if (ZSTD_getFrameContentSize(frame, frame_bytes) != size || size > 100 * frame_bytes + 4096)
    throw InputError(file, "corrupt or truncated morph file (the compressed data is damaged)");
  std::vector<char> image(size);
  const std::size_t got = ZSTD_decompress(image.data(), image.size(), frame, frame_bytes);
  if (ZSTD_isError(got) || got != size)
    throw InputError(file, std::string("corrupt or truncated morph file (the compressed data: ") +
                               (ZSTD_isError(got) ? ZSTD_getErrorName(got) : "short") + ")");
  return image;
}

LoadedMorph parse_image(const fs::path& file, const std::vector<char>& bytes, bool verify_checksum);

}  // namespace

LoadedMorph read_morph_file(const fs::path& file) {
  std::vector<char> bytes;
  {
    std::ifstream in(file, std::ios::binary | std::ios::ate);
    if (!in) throw InputError(file, "cannot open the morph file");
    bytes.resize(static_cast<std::size_t>(in.tellg()));
    in.seekg(0);
    if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())))
      throw InputError(file, "cannot read the morph file");
  }
  return parse_morph_file(file, bytes);
}

LoadedMorph parse_morph_file(const fs::path& file, const std::vector<char>& bytes,
                             bool verify_checksum) {
  if (bytes.size() < sizeof kMagic + 4 + 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw InputError(file, "not a metamorph morph file (no METAMORF header)");
  std::uint32_t version = 0;
  std::memcpy(&version, bytes.data() + sizeof kMagic, sizeof version);
  if (version >= 2 && version <= 6) {
    // Version 2 compresses a version-1 image, versions 3 to 6 one of their own version.
    const char inner = version == 2 ? 1 : static_cast<char>(version);
    const std::vector<char> image = decompress_image(file, bytes);
    if (image.size() < sizeof kMagic + 4 + 8 || std::memcmp(image.data(), kMagic, 8) != 0 ||
        image[8] != inner || image[9] != 0 || image[10] != 0 || image[11] != 0)
      throw InputError(file, "corrupt morph file (version " + std::to_string(version) +
                                 " holds no version-" + std::to_string(inner) + " image)");
    LoadedMorph out = parse_image(file, image, verify_checksum);
    out.options.version = version;
    return out;
  }
  if (version != 1)
    throw InputError(file, "morph file version " + std::to_string(version) +
                               " (this metamorph reads versions 1 to 6)");
  LoadedMorph out = parse_image(file, bytes, verify_checksum);
  out.options.version = 1;
  return out;
}

namespace {

/// The flags and the motion plan that follow the version.
/// \throw InputError naming `file` for an unknown interpolation or a truncated file
std::shared_ptr<const MotionPlan> read_options(Reader& r, const fs::path& file,
                                               std::uint32_t version, MorphFileOptions& options,
                                               bool& overlays) {
  const auto flags = r.get<std::uint32_t>();
  overlays = version >= 4 && (flags & 8u);
  options.second_pass = flags & 1u;
  options.geomorph = flags & 2u;
  options.relax_folds = flags & 16u;
  options.second_pass_criterion = version >= 3 && (flags & 4u) ? SecondPassCriterion::smallest_angle
                                                               : SecondPassCriterion::aspect_ratio;
  options.geomorph_window = r.get<double>();
  MotionPlan motion;
  const auto interpolation = r.get<std::uint32_t>();
  const auto newest = version >= 4 ? Interpolation::arap : Interpolation::rigid;
  if (interpolation > static_cast<std::uint32_t>(newest))
    throw InputError(file, "corrupt morph file (unknown interpolation)");
  motion.interpolation = static_cast<Interpolation>(interpolation);
  motion.source_placement.center = r.get_vec3();
  motion.source_placement.size = r.get<double>();
  motion.target_placement.center = r.get_vec3();
  motion.target_placement.size = r.get<double>();
  const double qw = r.get<double>(), qx = r.get<double>(), qy = r.get<double>(),
               qz = r.get<double>();
  motion.rotation = Eigen::Quaterniond(qw, qx, qy, qz);
  return std::make_shared<const MotionPlan>(motion);
}

/// The counts, the global morph vertices and the stored input meshes.
void read_vertices(Reader& r, SurfaceMorph& morph) {
  morph.source_vertex_count = r.get<std::int32_t>();
  morph.target_vertex_count = r.get<std::int32_t>();
  morph.matched_vertices = r.get<std::int32_t>();
  morph.vertices.resize(r.get_count(72));
  for (MorphVertex& v : morph.vertices) {
    v.source = r.get_vec3();
    v.target = r.get_vec3();
    v.source_index = r.get_index(morph.source_vertex_count, "source vertex", true);
    v.target_index = r.get_index(morph.target_vertex_count, "target vertex", true);
    v.insertion = r.get<double>();
    v.removal = r.get<double>();
  }
  for (std::optional<TriangleMesh>* mesh : {&morph.source_mesh, &morph.target_mesh})
    if (r.get<std::uint8_t>() != 0) *mesh = r.get_mesh();
}

/// One patch's problem: its vertices (by global id, with their domain points), faces and the
/// two edge tables.
void read_problem(Reader& r, const fs::path& file, const SurfaceMorph& morph, PatchMorph& patch) {
  const int global_count = static_cast<int>(morph.vertices.size());
  MorphProblem& p = patch.problem;
  p.motion = morph.motion;
  const std::size_t nv = r.get_count(28);
  p.vertices.resize(nv);
  patch.global_ids.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const int g = r.get_index(global_count, "global vertex");
    if (g < 0) throw InputError(file, "corrupt morph file (a patch vertex has no global id)");
    patch.global_ids[v] = g;
    MorphVertex mv = morph.vertices[g];
    mv.domain.x = r.get<double>();
    mv.domain.y = r.get<double>();
    if (!std::isfinite(mv.domain.x) || !std::isfinite(mv.domain.y))
      throw InputError(file, "corrupt morph file (a domain point is not finite)");
    mv.source_index = r.get_index(static_cast<int>(nv), "patch source vertex", true);
    mv.target_index = r.get_index(static_cast<int>(nv), "patch target vertex", true);
    p.vertices[v] = mv;
  }
  p.source_vertex_count = r.get<std::int32_t>();
  p.target_vertex_count = r.get<std::int32_t>();
  p.matched_vertices = r.get<std::int32_t>();
  const int local = static_cast<int>(nv);
  p.source_faces = r.get_faces(local);
  const std::size_t source_edges = r.get_count(16);
  p.source_edge_dissolve = EdgeTable(source_edges);
  for (std::size_t e = 0; e < source_edges; ++e) {
    const int a = r.get_index(local, "edge vertex"), b = r.get_index(local, "edge vertex");
    p.source_edge_dissolve.set(a, b, r.get<double>());
  }
  const std::size_t target_edges = r.get_count(16);
  p.target_edge_set = EdgeTable(target_edges);
  for (std::size_t e = 0; e < target_edges; ++e) {
    const int a = r.get_index(local, "edge vertex"), b = r.get_index(local, "edge vertex");
    const double s = r.get<double>();
    p.target_edges.push_back({a, b});
    p.target_edge_creation.push_back(s);
    p.target_edge_set.set(a, b, s);
  }
}

/// One patch's operation log (after its problem), each entry checked as far as it can be
/// without replaying it. Returns the number of triangles the log ever makes (more than any
/// triangle id it uses).
std::size_t read_log(Reader& r, const fs::path& file, PatchMorph& patch) {
  const int local = patch.problem.morph_vertex_count();
  OperationLog& log = patch.transformation.log;
  const std::size_t entries = r.get_count(21);
  std::vector<int> removed, distinct;
  std::vector<Face> added;  // both reused from operation to operation
  // Triangle ids are allocated deterministically, so an edit can only name ids below the
  // number of triangles ever made so far (the replay checks that they are alive).
  std::size_t triangles_made = patch.problem.source_faces.size();
  for (std::size_t i = 0; i < entries; ++i) {
    const double time = r.get<double>();
    // Frames apply the operations stamped up to their time: a stamp outside [0, 1] (or NaN)
    // would never be applied and leave the last frame short of the target.
    if (!(time >= 0.0 && time <= 1.0))
      throw InputError(file, "corrupt morph file (an operation stamp outside [0, 1])");
    const auto kind = r.get<std::uint8_t>();
    if (kind > static_cast<std::uint8_t>(OperationKind::eso_first_pass))
      throw InputError(file, "corrupt morph file (unknown operation kind)");
    const int vertex = r.get_index(local, "operation vertex", true);
    removed.resize(r.get_count(4));
    for (int& t : removed) {
      t = r.get<std::int32_t>();
      if (t < 0 || static_cast<std::size_t>(t) >= triangles_made)
        throw InputError(file, "corrupt morph file (an operation removes an unknown triangle)");
    }
    distinct.assign(removed.begin(), removed.end());
    std::sort(distinct.begin(), distinct.end());
    if (std::adjacent_find(distinct.begin(), distinct.end()) != distinct.end())
      throw InputError(file, "corrupt morph file (an operation removes a triangle twice)");
    r.get_faces(local, added);
    triangles_made += added.size();
    if (log.size() > 0 && time < log.entry(log.size() - 1).time)
      throw InputError(file, "corrupt morph file (operation stamps decrease)");
    log.append(time, static_cast<OperationKind>(kind), vertex, removed, added);
  }
  return triangles_made;
}

/// Image version 4's overlay section, checked: indices in range, windows inside [0, 1] and in
/// stamp order, crossing labels naming crossing points.
std::vector<OverlayGlides> read_overlays(Reader& r, const SurfaceMorph& morph,
                                         const std::vector<std::size_t>& triangle_bounds) {
  std::vector<OverlayGlides> out(morph.patches.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    OverlayGlides& o = out[i];
    const int nv = static_cast<int>(morph.patches[i].problem.vertices.size());
    const int tris = static_cast<int>(std::min<std::size_t>(triangle_bounds[i], 1u << 30));
    o.glides.resize(r.get_count(16 + 12));
    double last_end = 0.0;
    for (OverlayGlide& g : o.glides) {
      g.begin = r.get<double>();
      g.end = r.get<double>();
      if (!(0.0 <= g.begin && g.begin < g.end && g.end <= 1.0 && g.end >= last_end))
        r.fail("an overlay glide's window is out of order");
      last_end = g.end;
      g.first_old = static_cast<std::uint32_t>(o.old_triangles.size());
      g.old_count = static_cast<std::uint32_t>(r.get_count(4));
      for (std::uint32_t k = 0; k < g.old_count; ++k)
        o.old_triangles.push_back(r.get_index(tris, "overlay triangle"));
      g.first_point = static_cast<std::uint32_t>(o.points.size());
      g.point_count = static_cast<std::uint32_t>(r.get_count(12));
      for (std::uint32_t k = 0; k < g.point_count; ++k) {
        OverlayPoint p;
        p.vertex = r.get_index(nv, "overlay vertex", true);
        p.old_terms = r.get<std::uint32_t>();
        p.new_terms = r.get<std::uint32_t>();
        if (p.old_terms > 64 || p.new_terms > 64) r.fail("an overlay point has too many terms");
        p.first_term = static_cast<std::uint32_t>(o.terms.size());
        for (std::uint32_t t = 0; t < p.old_terms + p.new_terms; ++t) {
          const int v = r.get_index(nv, "overlay term vertex");
          o.terms.push_back({v, r.get<double>()});
        }
        o.points.push_back(p);
      }
      g.first_face = static_cast<std::uint32_t>(o.faces.size());
      const std::size_t faces = r.get_count(12);
      g.face_count = static_cast<std::uint32_t>(faces);
      for (std::size_t k = 0; k < faces; ++k) {
        Face f;
        for (int& label : f) {
          label = r.get<std::int32_t>();
          const bool crossing = label < 0 && ~label < static_cast<int>(g.point_count) &&
                                o.points[g.first_point + ~label].vertex < 0;
          if (label >= nv || (label < 0 && !crossing))
            r.fail("an overlay face label is out of range");
        }
        o.faces.push_back(f);
      }
    }
  }
  return out;
}

/// The fields after the version, the patches' checked replays and the glides.
LoadedMorph parse_fields(Reader& r, const fs::path& file, std::uint32_t version);

/// An image (version 1, 3, 4, 5 or 6): header, fields, checksum (docs/morph-file.md).
LoadedMorph parse_image(const fs::path& file, const std::vector<char>& bytes,
                        bool verify_checksum) {
  const std::size_t end = bytes.size() - 8;
  Reader r(file, bytes, end);
  for (std::size_t i = 0; i < sizeof kMagic; ++i) r.get<char>();
  const auto version = r.get<std::uint32_t>();  // 1, 3, 4, 5 or 6 (checked by the caller)
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + end, sizeof stored);
  // The checksum is a serial hash, byte after byte (~27 ms for the 20 MB image of max-planck ->
  // venus, on one core while the other idled): it runs beside the parsing now. Errors still
  // read as if it came first: whatever the parsing throws, a mismatch is reported instead. (The
  // parser never relied on the checksum: the fuzzer drives it without one.)
  std::future<bool> intact;
  if (verify_checksum)
    intact = std::async(std::launch::async,
                        [&bytes, end, stored] { return checksum(bytes.data(), end) == stored; });
  auto check_intact = [&] {
    if (intact.valid() && !intact.get())
      throw InputError(file, "corrupt or truncated morph file (checksum mismatch)");
  };
  LoadedMorph out;
  try {
    out = parse_fields(r, file, version);
    check_intact();
  } catch (...) {
    check_intact();  // (throws the mismatch instead of the parser's error)
    throw;
  }
  return out;
}

LoadedMorph parse_fields(Reader& r, const fs::path& file, std::uint32_t version) {
  LoadedMorph out;
  SurfaceMorph& morph = out.morph;
  bool has_overlays = false;
  morph.motion = read_options(r, file, version, out.options, has_overlays);
  read_vertices(r, morph);
  morph.patches.resize(r.get_count(4));
  if (morph.patches.empty()) throw InputError(file, "corrupt morph file (no patches)");
  // Each patch's validating replay, which also builds its glides without overlays (the
  // overlays come last in the file), starts as soon as the patch is read, while the next one is
  // parsed, at most one per core at a time. Errors read as if all parsing came first and the
  // replays after it, the lowest patch's first, whatever the timing: a parse error is thrown
  // here (the running replays are waited for, their outcome dropped), the replays' results
  // are collected in patch order at the end.
  const GeomorphOptions glide_options{
      .window = out.options.geomorph ? out.options.geomorph_window : 0.0, .overlays = has_overlays};
  const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::future<Geomorph>> replays;
  replays.reserve(morph.patches.size());
  std::vector<std::size_t> triangle_bounds;  // per patch: more than any triangle id it uses
  for (PatchMorph& patch : morph.patches) {
    read_problem(r, file, morph, patch);
    triangle_bounds.push_back(read_log(r, file, patch));
    if (replays.size() >= cores) replays[replays.size() - cores].wait();
    replays.push_back(std::async(std::launch::async, [&file, &patch, &glide_options] {
      return replay_checked(file, patch, glide_options);
    }));
  }
  std::vector<OverlayGlides> overlays;
  if (has_overlays) overlays = read_overlays(r, morph, triangle_bounds);
  if (!r.at_end()) throw InputError(file, "corrupt morph file (extra bytes after the patches)");
  std::vector<Geomorph> plain;
  plain.reserve(replays.size());
  for (std::future<Geomorph>& replay : replays) plain.push_back(replay.get());
  try {
    // The final glides from the plain ones, as compute_geomorphs derives them in the job (files
    // before version 4 have no overlay glides, so they keep their frames).
    out.glides = compute_geomorphs(morph, glide_options, std::move(overlays), plain);
  } catch (const std::exception& e) {
    throw InputError(file, std::string("corrupt morph file (its operation log does not replay: ") +
                               e.what() + ")");
  }
  // Arap morphs of version 4 were made with every chord oriented by its own normal.
  if (morph.motion->interpolation == Interpolation::arap)
    out.trajectories = std::make_shared<const ShapeTrajectories>(
        morph, ShapeTrajectoryOptions{.orient_by_target_surface = version >= 5});
  return out;
}

}  // namespace
}  // namespace metamorph
