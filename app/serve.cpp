#include "serve.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/errors.h"

namespace metamorph {
namespace fs = std::filesystem;
namespace {

std::string content_type(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".js") return "text/javascript";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  return "application/octet-stream";
}

void send_all(int fd, const std::string& data) {
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return;  // the browser went away
    sent += static_cast<std::size_t>(n);
  }
}

void respond(int fd, int status, const std::string& reason, const std::string& type,
             const std::string& body) {
  std::ostringstream head;
  head << "HTTP/1.1 " << status << ' ' << reason << "\r\nContent-Type: " << type
       << "\r\nContent-Length: " << body.size()
       << "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n";
  send_all(fd, head.str());
  send_all(fd, body);
}

void handle(int fd, const fs::path& folder, const ServeOptions& options) {
  std::string request;
  char buffer[65536];
  std::size_t header_end = std::string::npos;
  while (header_end == std::string::npos) {
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) return;
    request.append(buffer, static_cast<std::size_t>(n));
    header_end = request.find("\r\n\r\n");
    if (request.size() > (1u << 20) && header_end == std::string::npos) return;
  }
  std::istringstream line(request.substr(0, request.find("\r\n")));
  std::string method, target;
  line >> method >> target;
  const std::string path = target.substr(0, target.find('?'));
  if (method == "POST" && !options.post_path.empty() && path == options.post_path) {
    std::size_t length = 0;
    const std::string lower_headers = [&] {
      std::string h = request.substr(0, header_end);
      for (char& c : h) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return h;
    }();
    if (const auto at = lower_headers.find("content-length:"); at != std::string::npos)
      length = std::strtoul(lower_headers.c_str() + at + 15, nullptr, 10);
    std::string body = request.substr(header_end + 4);
    while (body.size() < length && body.size() < (64u << 20)) {
      const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      body.append(buffer, static_cast<std::size_t>(n));
    }
    try {
      respond(fd, 200, "OK", "text/plain; charset=utf-8", options.on_post(body));
    } catch (const std::exception& e) {
      respond(fd, 400, "Bad Request", "text/plain; charset=utf-8", e.what());
    }
    return;
  }
  if (method != "GET") return respond(fd, 405, "Method Not Allowed", "text/plain", "GET only\n");
  // Only files inside the folder: no "..", no absolute escapes.
  const fs::path relative = fs::path(path == "/" ? "/viewer/index.html" : path).relative_path();
  for (const auto& part : relative)
    if (part == "..") return respond(fd, 403, "Forbidden", "text/plain", "outside the folder\n");
  const fs::path file = folder / relative;
  std::ifstream in(file, std::ios::binary);
  if (!fs::is_regular_file(file) || !in)
    return respond(fd, 404, "Not Found", "text/plain", relative.string() + " not found\n");
  const std::string body((std::istreambuf_iterator<char>(in)), {});
  respond(fd, 200, "OK", content_type(file), body);
}

}  // namespace

void serve_folder(const fs::path& folder, const ServeOptions& options) {
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listener < 0) throw InputError({}, "cannot open a socket to serve the viewer");
  const int yes = 1;
  ::setsockopt(listener, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // this machine only
  address.sin_port = htons(static_cast<std::uint16_t>(options.port));
  if (::bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::listen(listener, 16) != 0) {
    ::close(listener);
    throw InputError({}, "cannot listen on 127.0.0.1:" + std::to_string(options.port) +
                             " (in use? try --port 0)");
  }
  socklen_t length = sizeof address;
  ::getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length);
  if (options.on_listening) options.on_listening(ntohs(address.sin_port));
  for (;;) {
    const int client = ::accept(listener, nullptr, nullptr);
    if (client < 0) continue;
    handle(client, folder, options);
    ::close(client);
  }
}

fs::path viewer_page() {
  if (const char* page = std::getenv("METAMORPH_VIEWER_PAGE")) return page;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (const fs::path& candidate :
       {exe.parent_path() / "metamorph-viewer.html",
        exe.parent_path().parent_path() / "viewer" / "metamorph-viewer.html"})
    if (fs::is_regular_file(candidate, ec)) return candidate;
  throw InputError({},
                   "the viewer page was not built (it needs node and the npm packages in "
                   "viewer/: run scripts/setup)");
}

}  // namespace metamorph
