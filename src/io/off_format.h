#pragma once
// OFF (and COFF, NOFF, CNOFF): a header with counts, vertex lines, face lines (private to src/io/;
// io/mesh_io.h is the interface).

#include <filesystem>
#include <string>
#include <string_view>

#include "io/mesh_parsing.h"

namespace metamorph::io_detail {

/// \throw InputError naming `path` and the line
TriangleMesh read_off(const std::filesystem::path& path, std::string_view text,
                      PendingPolygons& polygons);

/// The OFF text of `mesh` (exact coordinates).
std::string off_text(const TriangleMesh& mesh);

}  // namespace metamorph::io_detail
