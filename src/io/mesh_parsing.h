#pragma once
// What the mesh format readers and writers of src/io/ share (private to src/io/): line and
// token scanning with '#' comments, exact number parsing and printing, and polygon faces kept
// in their place until every vertex is read.

#include <cctype>
#include <charconv>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/mesh_io.h"
#include "mesh/triangle_mesh.h"

namespace metamorph::io_detail {

inline std::string lower(std::string s) {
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

/// Parses the whole token as a double / an integer (a leading '+' allowed); false otherwise.
bool parse_double(std::string_view token, double& value);
bool parse_int(std::string_view token, long long& value);

/// \throw InputError "FILE: line N: problem"
[[noreturn]] void fail_line(const std::filesystem::path& path, int line,
                            const std::string& problem);

/// A polygon face, triangulated once all vertices are read (an OBJ face may name vertices that
/// come later); a placeholder face keeps its place in the face order.
struct PendingPolygon {
  std::vector<int> indices;
  std::string where;
};
using PendingPolygons = std::vector<PendingPolygon>;
inline constexpr Face kPolygonPlaceholder{-1, -1, -1};

/// Appends a face read as `idx` (0-based): a triangle directly, a polygon as a placeholder.
/// \throw InputError naming `path` and `where` for fewer than 3 or too many vertices or a bad
///        index
void add_face(const std::filesystem::path& path, TriangleMesh& mesh, PendingPolygons& polygons,
              const std::vector<long long>& idx, const std::string& where);

/// Replaces each placeholder by its polygon's triangles.
/// \throw InputError naming `path` for a polygon that cannot be triangulated
void triangulate_pending(const std::filesystem::path& path, TriangleMesh& mesh,
                         const PendingPolygons& polygons, MeshReadNotes* notes);

/// Shortest text that reads back to exactly `v`, appended.
void append_double(std::string& out, double v);
void append_int(std::string& out, long long v);

/// "<prefix>x y z\n" for every vertex, then "<prefix>a b c\n" for every face (indices + base).
void append_lists(std::string& out, const TriangleMesh& mesh, const char* vertex_prefix,
                  const char* face_prefix, int index_base);

}  // namespace metamorph::io_detail
