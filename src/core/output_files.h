#pragma once
// Writing outputs so that a failure is always reported and never leaves a half-written file:
// every write goes through POSIX write(2) with its result checked (an ofstream reports a full
// disk only when its buffer is flushed, often in a destructor, where nobody looks), files are
// written to a temporary sibling and renamed into place, and an existing output is replaced
// only when the user asked for it (--force).

#include <filesystem>
#include <string_view>

namespace metamorph {

/// Writes `bytes` to `file` (created or truncated) and closes it.
/// \throw InputError naming `file` with the system's reason ("No space left on device", ...).
void write_bytes(const std::filesystem::path& file, std::string_view bytes);

/// The same through a temporary sibling renamed over `file`: the file is either the old one or
/// the complete new one. The temporary is removed on failure and on SIGINT/SIGTERM.
/// \throw InputError naming `file`.
void write_file_atomically(const std::filesystem::path& file, std::string_view bytes);

enum class OutputKind { file, folder };

/// Refuses an output that exists, unless `force` (then it is replaced when the new output is
/// complete); an existing output of the other kind (a file where a folder goes) is refused even
/// with `force`, since replacing it is never what was meant.
/// \throw InputError naming `path`.
void check_output_path(const std::filesystem::path& path, OutputKind kind, bool force);

}  // namespace metamorph
