#include "mesh/mesh_io.h"

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <vector>

#include "core/errors.h"
#include "core/output_files.h"
#include "mesh/polygon_triangulation.h"

namespace metamorph {
namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "no such file");
  if (fs::is_directory(path, ec)) throw InputError(path, "is a directory, not a mesh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string data = buffer.str();
  return data;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// Splits text into lines, strips '#' comments and surrounding blanks on request.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    while (pos_ < text_.size()) {
      std::size_t end = text_.find('\n', pos_);
      if (end == std::string_view::npos) end = text_.size();
      line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_number_;
      if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
        line = line.substr(0, hash);
      trim(line);
      if (!line.empty()) return true;
    }
    return false;
  }
  int line_number() const { return line_number_; }

  static void trim(std::string_view& s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_number_ = 0;
};

/// Whitespace-separated tokens of one line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : rest_(line) {}
  bool next(std::string_view& token) {
    LineReader::trim(rest_);
    if (rest_.empty()) return false;
    std::size_t end = 0;
    while (end < rest_.size() && !std::isspace(static_cast<unsigned char>(rest_[end]))) ++end;
    token = rest_.substr(0, end);
    rest_.remove_prefix(end);
    return true;
  }

 private:
  std::string_view rest_;
};

bool parse_double(std::string_view token, double& value) {
  // from_chars rejects a leading '+', which some exporters write.
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && ptr == token.data() + token.size();
}

bool parse_int(std::string_view token, long long& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && ptr == token.data() + token.size();
}

[[noreturn]] void fail_line(const fs::path& path, int line, const std::string& problem) {
  throw InputError(path, "line " + std::to_string(line) + ": " + problem);
}

/// A polygon face, triangulated once all vertices are read (an OBJ face may name vertices that
/// come later); a placeholder face keeps its place in the face order.
struct PendingPolygon {
  std::vector<int> indices;
  std::string where;
};
using PendingPolygons = std::vector<PendingPolygon>;
constexpr Face kPolygonPlaceholder{-1, -1, -1};

void add_face(const fs::path& path, TriangleMesh& mesh, PendingPolygons& polygons,
              const std::vector<long long>& idx, const std::string& where) {
  if (idx.size() < 3)
    throw InputError(path, where + ": a face with " + std::to_string(idx.size()) +
                               " vertices (a face needs at least 3)");
  if (idx.size() > static_cast<std::size_t>(kMaxPolygonVertices))
    throw InputError(path, where + ": a face with " + std::to_string(idx.size()) +
                               " vertices (metamorph triangulates polygons of up to " +
                               std::to_string(kMaxPolygonVertices) + ")");
  std::vector<int> indices;
  for (const long long i : idx) {
    if (i < 0 || i > INT32_MAX) throw InputError(path, where + ": bad vertex index");
    indices.push_back(static_cast<int>(i));
  }
  if (indices.size() == 3) {
    mesh.faces.push_back({indices[0], indices[1], indices[2]});
    return;
  }
  polygons.push_back({std::move(indices), where});
  mesh.faces.push_back(kPolygonPlaceholder);
}

/// Replaces each placeholder by its polygon's triangles.
void triangulate_pending(const fs::path& path, TriangleMesh& mesh, const PendingPolygons& polygons,
                         MeshReadNotes* notes) {
  if (polygons.empty()) return;
  std::vector<Face> faces;
  faces.reserve(mesh.faces.size() + polygons.size());
  std::size_t next = 0;
  int triangles = 0, largest = 0;
  for (const Face& f : mesh.faces) {
    if (f != kPolygonPlaceholder) {
      faces.push_back(f);
      continue;
    }
    const PendingPolygon& polygon = polygons[next++];
    for (const int v : polygon.indices)
      if (v >= mesh.num_vertices())
        throw InputError(path, polygon.where + ": a face refers to vertex " + std::to_string(v) +
                                   ", which does not exist");
    const auto split = triangulate_polygon(mesh.positions, polygon.indices);
    if (!split)
      throw InputError(path, polygon.where + ": a face with " +
                                 std::to_string(polygon.indices.size()) +
                                 " vertices that cannot be triangulated (it repeats a vertex, "
                                 "has no area or crosses itself)");
    faces.insert(faces.end(), split->begin(), split->end());
    triangles += static_cast<int>(split->size());
    largest = std::max(largest, static_cast<int>(polygon.indices.size()));
  }
  mesh.faces = std::move(faces);
  if (notes) {
    notes->polygons = static_cast<int>(polygons.size());
    notes->polygon_triangles = triangles;
    notes->largest_polygon = largest;
  }
}

TriangleMesh read_obj(const fs::path& path, std::string_view text, PendingPolygons& polygons) {
  TriangleMesh mesh;
  LineReader lines(text);
  std::string_view line, token;
  while (lines.next(line)) {
    Tokens tokens(line);
    tokens.next(token);
    if (token == "v") {
      Vec3 p;
      for (int i = 0; i < 3; ++i) {
        if (!tokens.next(token) || !parse_double(token, p[i]))
          fail_line(path, lines.line_number(), "a vertex needs three numeric coordinates");
      }
      mesh.positions.push_back(p);
    } else if (token == "f") {
      std::vector<long long> idx;
      while (tokens.next(token)) {
        const std::string_view first = token.substr(0, token.find('/'));
        long long i = 0;
        if (!parse_int(first, i) || i == 0)
          fail_line(path, lines.line_number(), "bad face index '" + std::string(token) + "'");
        // OBJ indices are 1-based; negative ones count back from the last vertex read.
        idx.push_back(i > 0 ? i - 1 : static_cast<long long>(mesh.positions.size()) + i);
      }
      add_face(path, mesh, polygons, idx, "line " + std::to_string(lines.line_number()));
    }
    // vt, vn, g, o, s, usemtl, mtllib, l, ... carry nothing metamorph needs.
  }
  return mesh;
}

TriangleMesh read_off(const fs::path& path, std::string_view text, PendingPolygons& polygons) {
  TriangleMesh mesh;
  LineReader lines(text);
  std::string_view line, token;
  if (!lines.next(line)) throw InputError(path, "the file holds only comments");
  Tokens header(line);
  header.next(token);
  const std::string keyword = lower(std::string(token));
  // OFF, COFF, NOFF, CNOFF: colours and normals follow the coordinates on the vertex lines.
  const bool has_keyword = keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "off";
  if (has_keyword && keyword != "off" && keyword != "coff" && keyword != "noff" &&
      keyword != "cnoff")
    throw InputError(path, "unsupported OFF variant '" + std::string(token) + "'");
  std::vector<long long> counts;
  auto take_counts = [&](Tokens& tk) {
    while (counts.size() < 3 && tk.next(token)) {
      long long c = 0;
      if (!parse_int(token, c) || c < 0)
        fail_line(path, lines.line_number(), "bad OFF header count '" + std::string(token) + "'");
      counts.push_back(c);
    }
  };
  if (!has_keyword) {
    Tokens again(line);
    take_counts(again);
  } else {
    take_counts(header);
  }
  while (counts.size() < 3) {
    if (!lines.next(line)) throw InputError(path, "truncated OFF header");
    Tokens tk(line);
    take_counts(tk);
  }
  const long long nv = counts[0], nf = counts[1];  // counts[2] (edges) is ignored
  // Counts come from the file: reserve no more than the text could hold, so a corrupt header is
  // reported as truncated instead of exhausting memory.
  const std::size_t most = text.size() / 6 + 1;
  mesh.positions.reserve(std::min(static_cast<std::size_t>(nv), most));
  for (long long v = 0; v < nv; ++v) {
    if (!lines.next(line))
      throw InputError(path, "truncated: the header announces " + std::to_string(nv) +
                                 " vertices, the file holds " + std::to_string(v));
    Tokens tk(line);
    Vec3 p;
    for (int i = 0; i < 3; ++i)
      if (!tk.next(token) || !parse_double(token, p[i]))
        fail_line(path, lines.line_number(), "a vertex needs three numeric coordinates");
    mesh.positions.push_back(p);
  }
  mesh.faces.reserve(std::min(static_cast<std::size_t>(nf), most));
  for (long long f = 0; f < nf; ++f) {
    if (!lines.next(line))
      throw InputError(path, "truncated: the header announces " + std::to_string(nf) +
                                 " faces, the file holds " + std::to_string(f));
    Tokens tk(line);
    long long n = 0;
    if (!tk.next(token) || !parse_int(token, n) || n < 0)
      fail_line(path, lines.line_number(), "bad face vertex count");
    std::vector<long long> idx;
    for (long long i = 0; i < n; ++i) {
      long long x = 0;
      if (!tk.next(token) || !parse_int(token, x))
        fail_line(path, lines.line_number(), "face has fewer indices than its count");
      idx.push_back(x);
    }
    add_face(path, mesh, polygons, idx, "line " + std::to_string(lines.line_number()));
  }
  return mesh;
}

// ---- PLY ----------------------------------------------------------------------------------

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

PlyType ply_type(const fs::path& path, std::string_view name) {
  static const std::map<std::string, PlyType, std::less<>> types = {
      {"char", PlyType::i8},    {"int8", PlyType::i8},     {"uchar", PlyType::u8},
      {"uint8", PlyType::u8},   {"short", PlyType::i16},   {"int16", PlyType::i16},
      {"ushort", PlyType::u16}, {"uint16", PlyType::u16},  {"int", PlyType::i32},
      {"int32", PlyType::i32},  {"uint", PlyType::u32},    {"uint32", PlyType::u32},
      {"float", PlyType::f32},  {"float32", PlyType::f32}, {"double", PlyType::f64},
      {"float64", PlyType::f64}};
  const auto it = types.find(name);
  if (it == types.end())
    throw InputError(path, "unknown PLY property type '" + std::string(name) + "'");
  return it->second;
}

int ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8:
    case PlyType::u8:
      return 1;
    case PlyType::i16:
    case PlyType::u16:
      return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32:
      return 4;
    case PlyType::f64:
      return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::f32;
  bool is_list = false;
  PlyType count_type = PlyType::u8;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

/// The value of type T stored in the first sizeof(T) bytes (already in native byte order).
template <class T>
double as(const unsigned char* bytes) {
  T v;
  std::memcpy(&v, bytes, sizeof v);
  return static_cast<double>(v);
}

class PlyBinaryCursor {
 public:
  PlyBinaryCursor(const fs::path& path, std::string_view data, bool big_endian)
      : path_(path), data_(data), swap_(big_endian != (std::endian::native == std::endian::big)) {}
  double read(PlyType t) {
    const int size = ply_size(t);
    if (pos_ + size > data_.size()) throw InputError(path_, "truncated binary PLY body");
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + pos_, size);
    pos_ += size;
    if (swap_) std::reverse(bytes, bytes + size);
    switch (t) {
      case PlyType::i8:
        return as<std::int8_t>(bytes);
      case PlyType::u8:
        return as<std::uint8_t>(bytes);
      case PlyType::i16:
        return as<std::int16_t>(bytes);
      case PlyType::u16:
        return as<std::uint16_t>(bytes);
      case PlyType::i32:
        return as<std::int32_t>(bytes);
      case PlyType::u32:
        return as<std::uint32_t>(bytes);
      case PlyType::f32:
        return as<float>(bytes);
      case PlyType::f64:
        return as<double>(bytes);
    }
    return 0.0;
  }

 private:
  const fs::path& path_;
  std::string_view data_;
  std::size_t pos_ = 0;
  bool swap_;
};

class PlyAsciiCursor {
 public:
  PlyAsciiCursor(const fs::path& path, std::string_view data) : path_(path), tokens_(data) {}
  double read(PlyType) {
    std::string_view token;
    double v = 0;
    if (!tokens_.next(token)) throw InputError(path_, "truncated ascii PLY body");
    if (!parse_double(token, v))
      throw InputError(path_, "bad number '" + std::string(token) + "' in PLY body");
    return v;
  }

 private:
  const fs::path& path_;
  Tokens tokens_;
};

template <class Cursor>
void read_ply_body(const fs::path& path, Cursor& cursor, const std::vector<PlyElement>& elements,
                   TriangleMesh& mesh, PendingPolygons& polygons) {
  for (const PlyElement& el : elements) {
    // An element without properties holds no bytes; its count alone must not make a loop.
    if (el.properties.empty()) continue;
    int ix = -1, iy = -1, iz = -1, iface = -1;
    for (int i = 0; i < static_cast<int>(el.properties.size()); ++i) {
      const std::string& n = el.properties[i].name;
      if (n == "x") ix = i;
      if (n == "y") iy = i;
      if (n == "z") iz = i;
      if (el.properties[i].is_list && (n == "vertex_indices" || n == "vertex_index")) iface = i;
    }
    if (el.name == "vertex" && (ix < 0 || iy < 0 || iz < 0))
      throw InputError(path, "PLY vertex element lacks x, y or z");
    for (long long r = 0; r < el.count; ++r) {
      Vec3 p(0, 0, 0);
      for (int i = 0; i < static_cast<int>(el.properties.size()); ++i) {
        const PlyProperty& prop = el.properties[i];
        if (prop.is_list) {
          const double n = cursor.read(prop.count_type);
          if (!(n >= 0 && n <= 1e6)) throw InputError(path, "bad PLY list length");
          std::vector<long long> idx;
          for (int k = 0; k < static_cast<int>(n); ++k) {
            const double x = cursor.read(prop.type);
            // A float "index" may be anything: out-of-range ones become -1 (a bad index).
            idx.push_back(x >= 0 && x <= INT32_MAX ? static_cast<long long>(x) : -1);
          }
          if (el.name == "face" && i == iface)
            add_face(path, mesh, polygons, idx, "face " + std::to_string(r));
        } else {
          const double v = cursor.read(prop.type);
          if (i == ix) p.x() = v;
          if (i == iy) p.y() = v;
          if (i == iz) p.z() = v;
        }
      }
      if (el.name == "vertex") mesh.positions.push_back(p);
    }
  }
}

TriangleMesh read_ply(const fs::path& path, std::string_view data, PendingPolygons& polygons) {
  const std::size_t header_end = data.find("end_header");
  if (data.substr(0, 3) != "ply") throw InputError(path, "not a PLY file (no 'ply' magic)");
  if (header_end == std::string_view::npos) throw InputError(path, "truncated PLY header");
  std::size_t body = data.find('\n', header_end);
  body = body == std::string_view::npos ? data.size() : body + 1;
  LineReader lines(data.substr(0, header_end));
  std::string_view line, token;
  std::string format;
  std::vector<PlyElement> elements;
  while (lines.next(line)) {
    Tokens tk(line);
    tk.next(token);
    if (token == "format") {
      tk.next(token);
      format = token;
    } else if (token == "element") {
      PlyElement el;
      tk.next(token);
      el.name = token;
      if (!tk.next(token) || !parse_int(token, el.count) || el.count < 0)
        throw InputError(path, "bad PLY element count");
      elements.push_back(el);
    } else if (token == "property") {
      if (elements.empty()) throw InputError(path, "PLY property before any element");
      PlyProperty prop;
      tk.next(token);
      if (token == "list") {
        prop.is_list = true;
        tk.next(token);
        prop.count_type = ply_type(path, token);
        tk.next(token);
      }
      prop.type = ply_type(path, token);
      tk.next(token);
      prop.name = token;
      elements.back().properties.push_back(prop);
    }
  }
  TriangleMesh mesh;
  const std::string_view payload = data.substr(body);
  if (format == "ascii") {
    PlyAsciiCursor cursor(path, payload);
    read_ply_body(path, cursor, elements, mesh, polygons);
  } else if (format == "binary_little_endian" || format == "binary_big_endian") {
    PlyBinaryCursor cursor(path, payload, format == "binary_big_endian");
    read_ply_body(path, cursor, elements, mesh, polygons);
  } else {
    throw InputError(path, "unknown PLY format '" + format + "'");
  }
  return mesh;
}

// ---- STL ----------------------------------------------------------------------------------

struct Vec3Less {
  bool operator()(const Vec3& a, const Vec3& b) const {
    return std::tie(a[0], a[1], a[2]) < std::tie(b[0], b[1], b[2]);
  }
};

TriangleMesh weld_soup(const std::vector<Vec3>& corners) {
  TriangleMesh mesh;
  std::map<Vec3, int, Vec3Less> index;
  std::vector<int> ids;
  ids.reserve(corners.size());
  for (const Vec3& p : corners) {
    auto [it, inserted] = index.emplace(p, mesh.num_vertices());
    if (inserted) mesh.positions.push_back(p);
    ids.push_back(it->second);
  }
  for (std::size_t i = 0; i + 2 < ids.size(); i += 3)
    mesh.faces.push_back({ids[i], ids[i + 1], ids[i + 2]});
  return mesh;
}

TriangleMesh read_stl(const fs::path& path, std::string_view data) {
  std::vector<Vec3> corners;
  const bool binary_size_matches = [&] {
    if (data.size() < 84) return false;
    std::uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    return data.size() == 84 + 50ull * n;
  }();
  if (binary_size_matches) {
    std::uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    for (std::uint32_t t = 0; t < n; ++t) {
      const char* rec = data.data() + 84 + 50ull * t + 12;  // skip the normal
      for (int c = 0; c < 3; ++c) {
        float xyz[3];
        std::memcpy(xyz, rec + 12 * c, 12);
        corners.emplace_back(xyz[0], xyz[1], xyz[2]);
      }
    }
  } else {
    if (lower(std::string(data.substr(0, 5))) != "solid")
      throw InputError(
          path,
          "neither ascii STL (no 'solid') nor binary STL (size does not match the triangle count)");
    LineReader lines(data);
    std::string_view line, token;
    while (lines.next(line)) {
      Tokens tk(line);
      tk.next(token);
      if (token != "vertex") continue;
      Vec3 p;
      for (int i = 0; i < 3; ++i)
        if (!tk.next(token) || !parse_double(token, p[i]))
          fail_line(path, lines.line_number(), "an STL vertex needs three coordinates");
      corners.push_back(p);
    }
    if (corners.size() % 3 != 0) throw InputError(path, "truncated ascii STL (incomplete facet)");
  }
  if (corners.empty()) throw InputError(path, "the STL file holds no triangles");
  return weld_soup(corners);
}

// ---- writers ------------------------------------------------------------------------------

void append_double(std::string& out, double v) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, result.ptr);
}

void append_int(std::string& out, long long v) {
  char buf[24];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, result.ptr);
}

/// "<prefix>x y z\n" for every vertex, then "<prefix>a b c\n" for every face (indices + base).
void append_lists(std::string& out, const TriangleMesh& mesh, const char* vertex_prefix,
                  const char* face_prefix, int index_base) {
  for (const Vec3& p : mesh.positions) {
    out += vertex_prefix;
    append_double(out, p.x());
    out += ' ';
    append_double(out, p.y());
    out += ' ';
    append_double(out, p.z());
    out += '\n';
  }
  for (const Face& f : mesh.faces) {
    out += face_prefix;
    append_int(out, f[0] + index_base);
    out += ' ';
    append_int(out, f[1] + index_base);
    out += ' ';
    append_int(out, f[2] + index_base);
    out += '\n';
  }
}

std::string obj_text(const TriangleMesh& mesh) {
  std::string out = "# written by metamorph\n";
  out.reserve(mesh.positions.size() * 60 + mesh.faces.size() * 24);
  append_lists(out, mesh, "v ", "f ", 1);
  return out;
}

std::string off_text(const TriangleMesh& mesh) {
  std::string out = "OFF\n";
  out.reserve(mesh.positions.size() * 60 + mesh.faces.size() * 24);
  append_int(out, mesh.num_vertices());
  out += ' ';
  append_int(out, mesh.num_faces());
  out += " 0\n";
  append_lists(out, mesh, "", "3 ", 0);
  return out;
}

std::string ply_bytes(const TriangleMesh& mesh) {
  static_assert(std::endian::native == std::endian::little,
                "binary PLY writer assumes little endian");
  std::string out =
      "ply\nformat binary_little_endian 1.0\ncomment written by metamorph\nelement vertex " +
      std::to_string(mesh.num_vertices()) +
      "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
      std::to_string(mesh.num_faces()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  const std::size_t header = out.size();
  out.resize(header + mesh.positions.size() * 24 + mesh.faces.size() * 13);
  char* dst = out.data() + header;
  for (const Vec3& p : mesh.positions) {
    const double xyz[3] = {p.x(), p.y(), p.z()};
    std::memcpy(dst, xyz, 24);
    dst += 24;
  }
  for (const Face& f : mesh.faces) {
    *dst++ = 3;
    const std::int32_t idx[3] = {f[0], f[1], f[2]};
    std::memcpy(dst, idx, 12);
    dst += 12;
  }
  return out;
}

}  // namespace

std::string format_double(double value) {
  std::string s;
  append_double(s, value);
  return s;
}

MeshFormat mesh_format_from_path(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".ply") return MeshFormat::ply;
  if (ext == ".stl") return MeshFormat::stl;
  throw InputError(path, "unknown mesh format '" + ext + "' (expected .obj, .off, .ply or .stl)");
}

std::string extension_of(MeshFormat format) {
  switch (format) {
    case MeshFormat::obj:
      return "obj";
    case MeshFormat::off:
      return "off";
    case MeshFormat::ply:
      return "ply";
    case MeshFormat::stl:
      return "stl";
  }
  return "";
}

TriangleMesh parse_mesh(const fs::path& name, MeshFormat format, std::string_view data,
                        MeshReadNotes* notes) {
  if (data.empty()) throw InputError(name, "the file is empty");
  PendingPolygons polygons;
  TriangleMesh mesh;
  switch (format) {
    case MeshFormat::obj:
      mesh = read_obj(name, data, polygons);
      break;
    case MeshFormat::off:
      mesh = read_off(name, data, polygons);
      break;
    case MeshFormat::ply:
      mesh = read_ply(name, data, polygons);
      break;
    case MeshFormat::stl:
      mesh = read_stl(name, data);
      break;
  }
  triangulate_pending(name, mesh, polygons, notes);
  return mesh;
}

TriangleMesh read_mesh(const fs::path& path, MeshReadNotes* notes) {
  const MeshFormat format = mesh_format_from_path(path);
  return parse_mesh(path, format, read_file(path), notes);
}

namespace {

/// The file content of `mesh` in the format `path`'s extension names.
std::string mesh_bytes(const fs::path& path, const TriangleMesh& mesh) {
  switch (mesh_format_from_path(path)) {
    case MeshFormat::obj:
      return obj_text(mesh);
    case MeshFormat::off:
      return off_text(mesh);
    case MeshFormat::ply:
      return ply_bytes(mesh);
    case MeshFormat::stl:
      break;
  }
  throw InputError(path, "writing STL is not supported (it loses connectivity)");
}

}  // namespace

void write_mesh(const fs::path& path, const TriangleMesh& mesh) {
  write_bytes(path, mesh_bytes(path, mesh));
}

void write_mesh_atomically(const fs::path& path, const TriangleMesh& mesh) {
  // mesh_bytes refuses an unknown extension before anything is written.
  write_file_atomically(path, mesh_bytes(path, mesh));
}

}  // namespace metamorph
