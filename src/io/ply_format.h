#pragma once
// PLY: ascii and binary (little and big endian) with any property types; written as binary little
// endian doubles (private to src/io/; io/mesh_io.h is the interface).

#include <filesystem>
#include <string>
#include <string_view>

#include "io/mesh_parsing.h"

namespace metamorph::io_detail {

/// \throw InputError naming `path`: a bad header, a truncated or malformed body
TriangleMesh read_ply(const std::filesystem::path& path, std::string_view data,
                      PendingPolygons& polygons);

/// The binary PLY bytes of `mesh` (exact coordinates).
std::string ply_bytes(const TriangleMesh& mesh);

}  // namespace metamorph::io_detail
