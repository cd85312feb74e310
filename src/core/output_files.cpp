#include "core/output_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "core/errors.h"
#include "core/interrupt_cleanup.h"

namespace metamorph {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& file, const std::string& what, int error) {
  throw InputError(file, what + " (" + std::strerror(error) + ")");
}

}  // namespace

void write_bytes(const fs::path& file, std::string_view bytes) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) fail(file, "cannot be opened for writing", errno);
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      ::close(fd);
      fail(file, "write failed", error);
    }
    written += static_cast<std::size_t>(n);
  }
  // close() is where NFS and some quota setups report a failed write.
  if (::close(fd) != 0) fail(file, "write failed", errno);
}

void write_file_atomically(const fs::path& file, std::string_view bytes) {
  // The temporary keeps the file name at its end, so its extension still says the format.
  const fs::path temporary =
      file.parent_path() / (".tmp-" + std::to_string(::getpid()) + "-" + file.filename().string());
  const RemoveOnInterrupt cleanup(temporary);
  try {
    write_bytes(temporary, bytes);
  } catch (const InputError& e) {
    std::error_code ec;
    fs::remove(temporary, ec);
    throw InputError(file, e.problem());  // the same problem, named by the real file
  }
  std::error_code ec;
  fs::rename(temporary, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw InputError(file, "cannot be written (" + ec.message() + ")");
  }
}

void check_output_path(const fs::path& path, OutputKind kind, bool force) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  if (!fs::exists(status)) return;
  const bool is_folder = fs::is_directory(fs::status(path, ec));
  if (kind == OutputKind::folder && !is_folder)
    throw InputError(path, "exists and is not a folder (the output must be a folder)");
  if (kind == OutputKind::file && is_folder)
    throw InputError(path, "is a folder (the output must be a file)");
  if (!force) throw InputError(path, "already exists (pass --force to replace it)");
}

}  // namespace metamorph
