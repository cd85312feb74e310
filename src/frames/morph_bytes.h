#pragma once
// The morph file's byte level (docs/morph-file.md): little-endian fields, counts checked against
// what is left of the file, indices against their bounds, and the image's checksum. Every
// reading error is an InputError naming the file (frames/morph_file.cpp reads and writes with
// these).

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "core/errors.h"
#include "mesh/triangle_mesh.h"

namespace metamorph::morph_bytes {

static_assert(std::endian::native == std::endian::little, "the morph file is little endian");

/// FNV-1a over the bytes: enough to tell a damaged file from a good one (not a signature).
inline std::uint64_t checksum(const char* data, std::size_t size) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

/// Appends fields to an image in memory.
class Writer {
 public:
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    // (A store into reserved space: an insert or resize per field was ~1/4 of the image's cost.)
    if (size_ + sizeof(T) > bytes_.size())
      bytes_.resize(std::max<std::size_t>(2 * bytes_.size(), 4096));
    std::memcpy(bytes_.data() + size_, &value, sizeof(T));
    size_ += sizeof(T);
  }
  void put_vec3(const Vec3& v) {
    put(v.x());
    put(v.y());
    put(v.z());
  }
  void put_count(std::size_t n) { put(static_cast<std::uint32_t>(n)); }
  void put_faces(std::span<const Face> faces) {
    put_count(faces.size());
    for (const Face& f : faces)
      for (int v : f) put(static_cast<std::int32_t>(v));
  }
  void put_mesh(const TriangleMesh& mesh) {
    put_count(mesh.positions.size());
    for (const Vec3& p : mesh.positions) put_vec3(p);
    put_faces(mesh.faces);
  }
  /// What was put (the writer is done with it: the caller may append to it or move it).
  std::vector<char>& bytes() {
    bytes_.resize(size_);
    return bytes_;
  }

 private:
  std::vector<char> bytes_;  ///< [0, size_) written, the rest reserved
  std::size_t size_ = 0;
};

/// Reads fields from bytes[0, end) in order; running past `end` is a truncated file.
class Reader {
 public:
  Reader(const std::filesystem::path& file, const std::vector<char>& bytes, std::size_t end)
      : file_(file), bytes_(bytes), end_(end) {}

  template <typename T>
  T get() {
    if (pos_ + sizeof(T) > end_) [[unlikely]]
      truncated();
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  Vec3 get_vec3() {
    const double x = get<double>(), y = get<double>(), z = get<double>();
    return {x, y, z};
  }
  /// A count of items of `item_bytes` each that must fit in what is left of the file.
  std::size_t get_count(std::size_t item_bytes) {
    const std::size_t n = get<std::uint32_t>();
    if (n * item_bytes > end_ - pos_)
      throw InputError(file_, "truncated or corrupt morph file (a count of " + std::to_string(n) +
                                  " items runs past the end)");
    return n;
  }
  /// An index in [0, bound), or -1 ("none") where `may_be_none`.
  int get_index(int bound, const char* what, bool may_be_none = false) {
    const std::int32_t v = get<std::int32_t>();
    if (v < (may_be_none ? -1 : 0) || v >= bound) [[unlikely]]
      out_of_range(what, v);
    return v;
  }
  std::vector<Face> get_faces(int vertex_bound) {
    std::vector<Face> faces;
    get_faces(vertex_bound, faces);
    return faces;
  }
  /// The same into `faces` (reused from operation to operation: no allocation per edit).
  void get_faces(int vertex_bound, std::vector<Face>& faces) {
    faces.resize(get_count(12));
    for (Face& f : faces)
      for (int& v : f) {
        v = get_index(vertex_bound, "face vertex");
        if (v < 0) throw InputError(file_, "corrupt morph file (a face vertex is -1)");
      }
  }
  TriangleMesh get_mesh() {
    TriangleMesh mesh;
    mesh.positions.resize(get_count(24));
    for (Vec3& p : mesh.positions) p = get_vec3();
    mesh.faces = get_faces(mesh.num_vertices());
    return mesh;
  }
  bool at_end() const { return pos_ == end_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file_, "corrupt morph file (" + what + ")");
  }

 private:
  // The throwing paths out of line, so that get() and get_index() inline into the parser's loops
  // (they were calls of their own, 6 % of extract's instructions).
  [[noreturn, gnu::cold, gnu::noinline]] void truncated() const {
    throw InputError(
        file_, "truncated morph file (ends inside its data at byte " + std::to_string(pos_) + ")");
  }
  [[noreturn, gnu::cold, gnu::noinline]] void out_of_range(const char* what, int v) const {
    throw InputError(file_, std::string("corrupt morph file (") + what + " " + std::to_string(v) +
                                " out of range)");
  }

  const std::filesystem::path& file_;
  const std::vector<char>& bytes_;
  std::size_t end_;
  std::size_t pos_ = 0;
};

}  // namespace metamorph::morph_bytes
