#pragma once
// OBJ: "v x y z" and "f a b c ..." lines (1-based or negative indices) (private to src/io/;
// io/mesh_io.h is the interface).

#include <filesystem>
#include <string>
#include <string_view>

#include "io/mesh_parsing.h"

namespace metamorph::io_detail {

/// \throw InputError naming `path` and the line
TriangleMesh read_obj(const std::filesystem::path& path, std::string_view text,
                      PendingPolygons& polygons);

/// The OBJ text of `mesh` (exact coordinates).
std::string obj_text(const TriangleMesh& mesh);

}  // namespace metamorph::io_detail
