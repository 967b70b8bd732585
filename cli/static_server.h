// A static HTTP/1.1 file server on 127.0.0.1 for `texmesh-gltf view`: URL prefixes mapped to folders,
// GET and HEAD, single byte ranges (206), nothing outside a folder (paths resolved, links followed and
// checked, regular files only), one thread per connection. Any static host serves a bundle the same way.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace texmesh::cli {

struct ServedFolder {
  std::string prefix;  // "/bundle/"
  std::filesystem::path folder;
};

class StaticServer {
 public:
  // Binds 127.0.0.1:`port` (0: a free port). Throws UserError when it cannot.
  StaticServer(std::vector<ServedFolder> folders, std::string index_redirect, int port);
  ~StaticServer();
  StaticServer(const StaticServer&) = delete;
  StaticServer& operator=(const StaticServer&) = delete;

  int port() const { return port_; }
  // Serves until `stop()` returns true (checked several times a second).
  void serve(const std::function<bool()>& stop);

 private:
  // What a connection's thread reads; shared, so a thread still answering outlives the server safely.
  struct Site {
    std::vector<ServedFolder> folders;
    std::string indexRedirect;  // where "/" sends the browser
  };
  static void answer(int client, const Site& site);
  std::shared_ptr<const Site> site_;
  int listener_ = -1;
  int port_ = 0;
};

// The response to one request line and Range header, for the server and its unit test: status, headers
// and the body's file and byte range (an empty path for a body held in `text`).
struct StaticAnswer {
  int status = 404;
  std::string contentType = "text/plain";
  std::string location;      // for 302
  std::filesystem::path file;
  std::uint64_t offset = 0, length = 0, fileSize = 0;
  std::string text;
};
StaticAnswer resolve_request(const std::vector<ServedFolder>& folders, const std::string& index_redirect, const std::string& target,
                             const std::string& range_header);

}  // namespace texmesh::cli
