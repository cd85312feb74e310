#pragma once
// The local web server behind `metamorph view` and `metamorph pick`: static files from one
// folder, on 127.0.0.1 only, plus one POST handler. Small on purpose (one connection at a time,
// GET and POST, Connection: close): it serves a page and its data files to the browser on the
// same machine, nothing else.

#include <filesystem>
#include <functional>
#include <string>

namespace metamorph {

struct ServeOptions {
  int port = 8765;  ///< 0: any free port
  /// Called once listening, with the port (to print the address).
  std::function<void(int)> on_listening;
  /// POST path -> handler(body) returning the response text; throws to answer 400.
  std::string post_path;
  std::function<std::string(const std::string&)> on_post;
};

/// Serves `folder` until the process is interrupted.
/// \throw InputError when the port cannot be bound
void serve_folder(const std::filesystem::path& folder, const ServeOptions& options);

/// The built page (viewer/build.mjs output): $METAMORPH_VIEWER_PAGE, or beside the executable.
/// \throw InputError when it was not built
std::filesystem::path viewer_page();

}  // namespace metamorph
