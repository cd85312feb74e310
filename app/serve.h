#pragma once
// The local web server behind `metamorph view` and `metamorph pick`: static files from one
// folder, on 127.0.0.1 only, plus one POST handler. Small on purpose (one connection at a time,
// GET and POST, Connection: close): it serves a page and its data files to the browser on the
// same machine, nothing else. Listening on the loopback address is not enough for that: a web
// site the user visits can make the browser send requests there, so
//  - a request whose Host is not 127.0.0.1:PORT or localhost:PORT is refused (403): a site that
//    rebinds its own name to 127.0.0.1 (DNS rebinding) could otherwise read the files;
//  - the POST needs the run's random token in an X-Metamorph-Token header, and a cross-site
//    Origin is refused: another site can send a POST but cannot know the token (it is only in
//    the address the command prints), and the custom header makes the browser ask first (a
//    CORS preflight, which this server never grants).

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
  /// The value the POST's X-Metamorph-Token header must have (make_token()); required with
  /// on_post.
  std::string post_token;
};

/// Serves `folder` until the process is interrupted.
/// \pre options.on_post is empty or options.post_token is not
/// \throw InputError when the port cannot be bound
void serve_folder(const std::filesystem::path& folder, const ServeOptions& options);

/// A fresh random token (128 bits from the system's random source, as hex).
std::string make_token();

/// The built page (viewer/build.mjs output): $METAMORPH_VIEWER_PAGE, or beside the executable.
/// \throw InputError when it was not built
std::filesystem::path viewer_page();

}  // namespace metamorph
