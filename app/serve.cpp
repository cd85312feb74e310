#include "serve.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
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

struct Request {
  std::string method, path;
  std::map<std::string, std::string> headers;  ///< names in lower case
  std::string body;
};

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

/// Reads the request line, the headers and (up to Content-Length, at most 64 MB) the body;
/// false when the connection ends first.
bool read_request(int fd, Request& request) {
  std::string data;
  char buffer[65536];
  std::size_t header_end = std::string::npos;
  while (header_end == std::string::npos) {
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) return false;
    data.append(buffer, static_cast<std::size_t>(n));
    header_end = data.find("\r\n\r\n");
    if (data.size() > (1u << 20) && header_end == std::string::npos) return false;
  }
  std::istringstream lines(data.substr(0, header_end));
  std::string line, target;
  std::getline(lines, line);
  std::istringstream(line) >> request.method >> target;
  request.path = target.substr(0, target.find('?'));
  while (std::getline(lines, line)) {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::size_t begin = line.find_first_not_of(" \t", colon + 1);
    const std::size_t last = line.find_last_not_of(" \t\r");
    request.headers[lower(line.substr(0, colon))] =
        begin == std::string::npos || last < begin ? "" : line.substr(begin, last + 1 - begin);
  }
  const auto length = request.headers.find("content-length");
  const std::size_t wanted =
      length == request.headers.end() ? 0 : std::strtoul(length->second.c_str(), nullptr, 10);
  request.body = data.substr(header_end + 4);
  while (request.body.size() < wanted && request.body.size() < (64u << 20)) {
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    request.body.append(buffer, static_cast<std::size_t>(n));
  }
  return true;
}

std::string header(const Request& request, const std::string& name) {
  const auto it = request.headers.find(name);
  return it == request.headers.end() ? std::string() : it->second;
}

/// Is `value` this server's own address (host[:port] or an origin http://host:port)?
bool is_own_address(const std::string& value, int port) {
  const std::string v = lower(value), number = std::to_string(port);
  const std::size_t colon = v.rfind(':');
  if (colon == std::string::npos || v.compare(colon + 1, std::string::npos, number) != 0)
    return false;
  const std::string host = v.substr(0, colon);
  return host == "127.0.0.1" || host == "localhost";
}

/// Compares without stopping at the first difference (the time says nothing about the token).
bool same_token(const std::string& a, const std::string& b) {
  unsigned char difference = a.size() != b.size();
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    difference |= static_cast<unsigned char>(a[i] ^ b[i]);
  return difference == 0;
}

void answer_post(int fd, const Request& request, int port, const ServeOptions& options) {
  const std::string origin = header(request, "origin");
  if (!origin.empty() &&
      !(origin.rfind("http://", 0) == 0 && is_own_address(origin.substr(7), port)))
    return respond(fd, 403, "Forbidden", "text/plain", "a save from another site\n");
  if (!same_token(header(request, "x-metamorph-token"), options.post_token))
    return respond(fd, 403, "Forbidden", "text/plain",
                   "no or a wrong save token (open the address the command printed)\n");
  try {
    respond(fd, 200, "OK", "text/plain; charset=utf-8", options.on_post(request.body));
  } catch (const std::exception& e) {
    respond(fd, 400, "Bad Request", "text/plain; charset=utf-8", e.what());
  }
}

void handle(int fd, const fs::path& folder, int port, const ServeOptions& options) {
  Request request;
  if (!read_request(fd, request)) return;
  if (!is_own_address(header(request, "host"), port))
    return respond(fd, 403, "Forbidden", "text/plain",
                   "only http://127.0.0.1:" + std::to_string(port) +
                       " or http://localhost:" + std::to_string(port) + " is served here\n");
  if (request.method == "POST" && !options.post_path.empty() && request.path == options.post_path)
    return answer_post(fd, request, port, options);
  if (request.method != "GET")
    return respond(fd, 405, "Method Not Allowed", "text/plain", "GET only\n");
  // Only files inside the folder: no "..", no absolute escapes.
  const fs::path relative =
      fs::path(request.path == "/" ? "/viewer/index.html" : request.path).relative_path();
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
  if (options.on_post && options.post_token.empty())
    throw InternalError("serve_folder: a POST handler without a token");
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
  const int port = ntohs(address.sin_port);
  if (options.on_listening) options.on_listening(port);
  for (;;) {
    const int client = ::accept(listener, nullptr, nullptr);
    if (client < 0) continue;
    handle(client, folder, port, options);
    ::close(client);
  }
}

std::string make_token() {
  std::random_device random;  // /dev/urandom on Linux
  std::string token;
  char hex[9];
  for (int i = 0; i < 4; ++i) {
    std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(random()));
    token += hex;
  }
  return token;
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
