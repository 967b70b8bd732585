#include "static_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <map>
#include <thread>

#include "texmesh/user_error.h"

namespace texmesh::cli {
namespace {

namespace fs = std::filesystem;

const std::map<std::string, std::string>& mime_types() {
  static const std::map<std::string, std::string> types{
      {".html", "text/html; charset=utf-8"}, {".js", "text/javascript"}, {".mjs", "text/javascript"}, {".json", "application/json"},
      {".wasm", "application/wasm"}, {".gltf", "model/gltf+json"}, {".glb", "model/gltf-binary"}, {".bin", "application/octet-stream"},
      {".jpg", "image/jpeg"}, {".jpeg", "image/jpeg"}, {".png", "image/png"}, {".css", "text/css"}, {".pack", "application/octet-stream"}};
  return types;
}

// %XX escapes decoded; false for a malformed escape or a NUL.
bool percent_decode(const std::string& in, std::string& out) {
  out.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      out.push_back(in[i]);
      continue;
    }
    unsigned value = 0;
    if (i + 2 >= in.size() || std::from_chars(in.data() + i + 1, in.data() + i + 3, value, 16).ptr != in.data() + i + 3 || value == 0) return false;
    out.push_back(char(value));
    i += 2;
  }
  return true;
}

// "bytes=a-b" or "bytes=a-" against a file of `size` bytes; false when absent or not satisfiable.
bool parse_range(const std::string& header, std::uint64_t size, std::uint64_t& first, std::uint64_t& last) {
  const std::string prefix = "bytes=";
  if (header.rfind(prefix, 0) != 0) return false;
  const std::string spec = header.substr(prefix.size());
  const auto dash = spec.find('-');
  if (dash == std::string::npos || spec.find(',') != std::string::npos) return false;
  const char* b = spec.data();
  if (std::from_chars(b, b + dash, first).ptr != b + dash || dash == 0) return false;
  last = size ? size - 1 : 0;
  if (dash + 1 < spec.size() && std::from_chars(b + dash + 1, b + spec.size(), last).ptr != b + spec.size()) return false;
  if (size == 0 || first >= size || first > last) return false;
  last = std::min(last, size - 1);
  return true;
}

bool send_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t sent = ::send(fd, data, n, MSG_NOSIGNAL);
    if (sent <= 0) return false;
    data += sent;
    n -= std::size_t(sent);
  }
  return true;
}

}  // namespace

StaticAnswer resolve_request(const std::vector<ServedFolder>& folders, const std::string& index_redirect, const std::string& target,
                             const std::string& range_header) {
  StaticAnswer a;
  std::string path;
  if (!percent_decode(target.substr(0, target.find_first_of("?#")), path)) {
    a.status = 400;
    a.text = "bad request path\n";
    return a;
  }
  if (path == "/") {
    a.status = 302;
    a.location = index_redirect;
    return a;
  }
  for (const ServedFolder& f : folders) {
    if (path.rfind(f.prefix, 0) != 0) continue;
    std::error_code ec;
    const fs::path root = fs::canonical(f.folder, ec);
    const fs::path full = fs::weakly_canonical(root / fs::path(path.substr(f.prefix.size())).relative_path(), ec);
    const auto [end, _] = std::mismatch(root.begin(), root.end(), full.begin(), full.end());
    if (ec || end != root.end() || !fs::is_regular_file(full, ec)) break;  // outside the folder, or not a plain file
    a.file = full;
    a.fileSize = fs::file_size(full, ec);
    const auto type = mime_types().find(full.extension().string());
    a.contentType = type == mime_types().end() ? "application/octet-stream" : type->second;
    std::uint64_t first = 0, last = 0;
    if (range_header.empty()) {
      a.status = 200;
      a.length = a.fileSize;
    } else if (parse_range(range_header, a.fileSize, first, last)) {
      a.status = 206;
      a.offset = first;
      a.length = last - first + 1;
    } else {
      a.status = 416;
      a.file.clear();
    }
    return a;
  }
  a.text = "not found\n";
  return a;
}

StaticServer::StaticServer(std::vector<ServedFolder> folders, std::string index_redirect, int port)
    : site_(std::make_shared<const Site>(Site{std::move(folders), std::move(index_redirect)})) {
  listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listener_ < 0) throw UserError(std::string("cannot open a socket: ") + std::strerror(errno));
  const int yes = 1;
  ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(std::uint16_t(port));
  if (::bind(listener_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(listener_, 64) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listener_);
    throw UserError("cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + why);
  }
  socklen_t len = sizeof addr;
  ::getsockname(listener_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
}

StaticServer::~StaticServer() {
  if (listener_ >= 0) ::close(listener_);
}

void StaticServer::serve(const std::function<bool()>& stop) {
  while (!stop()) {
    pollfd p{listener_, POLLIN, 0};
    if (::poll(&p, 1, 200) <= 0) continue;
    const int client = ::accept(listener_, nullptr, nullptr);
    if (client < 0) continue;
    std::thread([site = site_, client] {
      answer(client, *site);
      ::close(client);
    }).detach();
  }
}

// One connection, keep-alive: requests until the client closes or sends something this server does not read.
void StaticServer::answer(int client, const Site& site) {
  const int yes = 1;
  ::setsockopt(client, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  timeval timeout{30, 0};
  ::setsockopt(client, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  std::string buffer;
  char chunk[4096];
  for (;;) {
    std::size_t head_end;
    while ((head_end = buffer.find("\r\n\r\n")) == std::string::npos) {
      if (buffer.size() > 65536) return;
      const ssize_t got = ::recv(client, chunk, sizeof chunk, 0);
      if (got <= 0) return;
      buffer.append(chunk, std::size_t(got));
    }
    const std::string head = buffer.substr(0, head_end);
    buffer.erase(0, head_end + 4);
    const auto line_end = head.find("\r\n");
    const std::string line = head.substr(0, line_end);
    const auto sp1 = line.find(' '), sp2 = line.rfind(' ');
    if (sp1 == std::string::npos || sp2 <= sp1) return;
    const std::string method = line.substr(0, sp1), target = line.substr(sp1 + 1, sp2 - sp1 - 1);
    std::string range;
    for (std::size_t at = line_end; at != std::string::npos && at < head.size();) {
      const auto next = head.find("\r\n", at + 2);
      const std::string field = head.substr(at + 2, next == std::string::npos ? std::string::npos : next - at - 2);
      if (field.size() > 6 && strncasecmp(field.c_str(), "range:", 6) == 0) range = field.substr(field.find_first_not_of(' ', 6));
      at = next;
    }
    if (method != "GET" && method != "HEAD") return;
    const StaticAnswer a = resolve_request(site.folders, site.indexRedirect, target, range);
    static const std::map<int, const char*> reasons{{200, "OK"}, {206, "Partial Content"}, {302, "Found"}, {400, "Bad Request"}, {404, "Not Found"},
                                                    {416, "Range Not Satisfiable"}};
    const std::uint64_t length = a.file.empty() ? a.text.size() : a.length;
    std::string headers = "HTTP/1.1 " + std::to_string(a.status) + " " + reasons.at(a.status) + "\r\nContent-Type: " + a.contentType +
                          "\r\nContent-Length: " + std::to_string(length) + "\r\nAccept-Ranges: bytes\r\nCache-Control: no-cache\r\n";
    if (a.status == 206) headers += "Content-Range: bytes " + std::to_string(a.offset) + "-" + std::to_string(a.offset + a.length - 1) + "/" + std::to_string(a.fileSize) + "\r\n";
    if (a.status == 416) headers += "Content-Range: bytes */" + std::to_string(a.fileSize) + "\r\n";
    if (!a.location.empty()) headers += "Location: " + a.location + "\r\n";
    headers += "\r\n";
    if (!send_all(client, headers.data(), headers.size())) return;
    if (method == "HEAD") continue;
    if (a.file.empty()) {
      if (!send_all(client, a.text.data(), a.text.size())) return;
      continue;
    }
    std::ifstream in(a.file, std::ios::binary);
    in.seekg(std::streamoff(a.offset));
    for (std::uint64_t left = a.length; left > 0;) {
      const std::size_t n = std::size_t(std::min<std::uint64_t>(left, sizeof chunk));
      if (!in.read(chunk, std::streamsize(n)) || !send_all(client, chunk, n)) return;
      left -= n;
    }
  }
}

}  // namespace texmesh::cli
