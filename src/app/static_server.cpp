// A static file server on the loopback interface for `seqsim view --serve`: GET and HEAD of
// files under one folder, one connection at a time (a page and its data, for one user).

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <sys/time.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "seqsim/core/error.hpp"
#include "static_server.hpp"

namespace fs = std::filesystem;

namespace seqsim::app {
namespace {

std::string content_type(const fs::path& path) {
  const std::string extension = path.extension().string();
  if (extension == ".html") return "text/html; charset=utf-8";
  if (extension == ".js") return "text/javascript; charset=utf-8";
  if (extension == ".css") return "text/css; charset=utf-8";
  if (extension == ".png") return "image/png";
  if (extension == ".json") return "application/json";
  return "application/octet-stream";
}

void send_all(int socket, const std::string& data) {
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(socket, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return;  // the client went away
    sent += static_cast<std::size_t>(n);
  }
}

void respond(int socket, int status, const std::string& reason, const std::string& type, const std::string& body,
             bool with_body) {
  std::ostringstream head;
  head << "HTTP/1.0 " << status << " " << reason << "\r\nContent-Type: " << type << "\r\nContent-Length: " << body.size()
       << "\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n";
  send_all(socket, head.str());
  if (with_body) send_all(socket, body);
}

/// The file a request path names under \p root, or empty when it leaves root or is no file.
fs::path resolve(const fs::path& root, std::string target) {
  target = target.substr(0, target.find_first_of("?#"));
  std::string decoded;
  for (std::size_t i = 0; i < target.size(); ++i) {
    if (target[i] == '%') {
      const auto hex = [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; };
      if (i + 2 >= target.size() || !hex(target[i + 1]) || !hex(target[i + 2])) return {};
      decoded += static_cast<char>(std::stoi(target.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      decoded += target[i];
    }
  }
  if (decoded.empty() || decoded.front() != '/' || decoded.find('\0') != std::string::npos) return {};
  if (decoded.back() == '/') decoded += "index.html";
  const fs::path relative = fs::path(decoded.substr(1)).lexically_normal();
  if (relative.empty() || relative.is_absolute() || *relative.begin() == "..") return {};
  // Inside the root once links are followed, too.
  std::error_code ec;
  const fs::path path = fs::canonical(root / relative, ec);
  if (ec || !fs::is_regular_file(path)) return {};
  const auto mismatch = std::mismatch(root.begin(), root.end(), path.begin(), path.end());
  return mismatch.first == root.end() ? path : fs::path();
}

void handle(int client, const fs::path& root) {
  std::string request;
  char buffer[4096];
  while (request.find("\r\n\r\n") == std::string::npos && request.size() < 65536) {
    const ssize_t n = ::recv(client, buffer, sizeof buffer, 0);
    if (n <= 0) return;
    request.append(buffer, static_cast<std::size_t>(n));
  }
  std::istringstream line(request.substr(0, request.find("\r\n")));
  std::string method, target;
  line >> method >> target;
  if (method != "GET" && method != "HEAD") {
    respond(client, 405, "Method Not Allowed", "text/plain", "only GET and HEAD\n", true);
    return;
  }
  fs::path path;
  try {
    path = resolve(root, target);
  } catch (const std::exception&) {
    path.clear();  // a malformed escape
  }
  if (path.empty()) {
    respond(client, 404, "Not Found", "text/plain", "not found\n", method == "GET");
    return;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream body;
  body << in.rdbuf();
  respond(client, 200, "OK", content_type(path), body.str(), method == "GET");
}

}  // namespace

void serve_directory(const std::string& directory, int port) {
  const fs::path root = fs::canonical(directory);
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listener < 0) throw Error(std::string("--serve: cannot open a socket: ") + std::strerror(errno));
  const int yes = 1;
  ::setsockopt(listener, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 || ::listen(listener, 16) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(listener);
    throw Error("--serve: cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + reason);
  }
  socklen_t length = sizeof address;
  ::getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length);
  std::cout << "seqsim: serving " << root.string() << " on http://127.0.0.1:" << ntohs(address.sin_port)
            << "/ (Ctrl-C stops)" << std::endl;
  for (;;) {
    const int client = ::accept(listener, nullptr, nullptr);
    if (client < 0) {
      // A connection that went away, or no descriptor free for a moment: wait for the next.
      if (errno == EINTR || errno == ECONNABORTED || errno == EPROTO || errno == EAGAIN) continue;
      if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) {
        ::usleep(100000);
        continue;
      }
      const std::string reason = std::strerror(errno);
      ::close(listener);
      throw Error("--serve: " + reason);
    }
    // One connection at a time: one that sends nothing (a browser's speculative preconnect) is
    // given up after two seconds rather than blocking the others.
    timeval timeout{2, 0};
    ::setsockopt(client, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    ::setsockopt(client, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
    handle(client, root);
    ::close(client);
  }
}

}  // namespace seqsim::app
