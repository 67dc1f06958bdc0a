#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace lancer::serve {

// A reply to a GET request: a status, a type and either a body or a stream. Every reply also
// carries `headers`.
struct HttpReply {
  int status = 200;
  std::string content_type;
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  // When set, the body is sent in chunks: each call returns the next one, or "" to end it
  // (the connection is then closed). Called on the connection's own thread.
  std::function<std::string()> stream;
};

// The minimal HTTP server `lancer watch` needs: GET routes on exact paths (any other path is
// a 404), bound to one address. Implemented by the module lancer-http.so (cpp-httplib), so that
// the commands that serve nothing do not load the HTTP, TLS and compression libraries.
class HttpServer {
 public:
  using Route = std::function<void(HttpReply&)>;
  virtual ~HttpServer() = default;

  // Before Bind.
  virtual void Get(const std::string& path, Route route) = 0;
  // Binds `host`:`port` (0: any free port), refusing a port in use; the port, or -1.
  virtual int Bind(const std::string& host, int port) = 0;
  // Serves the requests until Stop (from another thread).
  virtual void Listen() = 0;
  virtual void Stop() = 0;
};

// A new server from the module; null with `error` set when the module cannot be loaded.
std::unique_ptr<HttpServer> MakeHttpServer(std::string& error);

}  // namespace lancer::serve
