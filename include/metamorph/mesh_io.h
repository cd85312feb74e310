#pragma once
// Reading and writing triangle meshes (public; one file per format in src/io/): OBJ, OFF, PLY
// (ascii, binary little/big endian), STL (ascii and binary). Coordinates are parsed into double
// exactly (std::from_chars) and written with the shortest representation that reads back to the
// same double (std::to_chars), so a frame written at t = 0 re-reads bit for bit equal to the source
// file.

#include <filesystem>
#include <string>
#include <string_view>

#include "metamorph/triangle_mesh.h"

namespace metamorph {

enum class MeshFormat { obj, off, ply, stl };

/// Format from the file extension (case-insensitive).
/// \throw InputError for an unknown extension.
MeshFormat mesh_format_from_path(const std::filesystem::path& path);

/// File extension (without dot) of a format.
std::string extension_of(MeshFormat format);

/// What reading changed about the file's faces (for a warning and stats.json).
struct MeshReadNotes {
  int polygons = 0;           ///< polygon faces (4 or more vertices) triangulated
  int polygon_triangles = 0;  ///< triangles they became
  int largest_polygon = 0;    ///< vertices of the largest one
};

/// Reads a mesh. Polygon faces are triangulated (mesh/polygon_triangulation.h) in place, and
/// `notes` (if given) says how many. STL's triangle soup is welded by identical coordinates; in
/// the indexed formats two vertices at identical coordinates stay two vertices.
/// \throw InputError naming the file: unreadable, empty, truncated, malformed, a face with fewer
///        than 3 or more than kMaxPolygonVertices vertices, a polygon that cannot be
///        triangulated.
TriangleMesh read_mesh(const std::filesystem::path& path, MeshReadNotes* notes = nullptr);

/// The same on a file's content in memory; `name` is used in messages (fuzzing, tests).
/// \throw InputError naming `name`.
TriangleMesh parse_mesh(const std::filesystem::path& name, MeshFormat format, std::string_view data,
                        MeshReadNotes* notes = nullptr);

/// Writes a mesh; the format follows the extension (obj, off, ply; ply is binary).
/// \throw InputError when the file cannot be written.
void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh);

/// The same through a temporary sibling renamed into place: the file is either the old one or
/// the complete new one, never half written.
void write_mesh_atomically(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace metamorph
