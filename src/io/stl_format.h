#pragma once
// STL: ascii and binary triangle soups, welded by identical coordinates (read only: STL loses
// connectivity) (private to src/io/; io/mesh_io.h is the interface).

#include <filesystem>
#include <string>
#include <string_view>

#include "io/mesh_parsing.h"

namespace metamorph::io_detail {

/// \throw InputError naming `path`: truncated or malformed
TriangleMesh read_stl(const std::filesystem::path& path, std::string_view data);

}  // namespace metamorph::io_detail
