// The module lancer-http.so: serve::HttpServer on cpp-httplib. The only file that includes
// httplib.h; loaded by `lancer watch` alone (serve/http_server.cpp).
#include <httplib.h>
#include <sys/socket.h>

#include "serve/http_server.h"

namespace lancer::serve {
namespace {

class HttplibServer final : public HttpServer {
 public:
  HttplibServer() {
    // Not httplib's default SO_REUSEPORT: a second server on a port in use must fail rather
    // than share the port's requests with the first.
    http_.set_socket_options([](int socket) {
      int yes = 1;
      setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    });
  }

  void Get(const std::string& path, Route route) override {
    // httplib's patterns are regular expressions: the path's characters are taken literally.
    std::string pattern;
    for (char c : path) {
      if (std::string_view("\\^$.|?*+()[]{}").find(c) != std::string_view::npos) pattern += '\\';
      pattern += c;
    }
    http_.Get(pattern, [route = std::move(route)](const httplib::Request&, httplib::Response& out) {
      HttpReply reply;
      route(reply);
      out.status = reply.status;
      for (const auto& [name, value] : reply.headers) out.set_header(name, value);
      if (reply.stream) {
        out.set_chunked_content_provider(
            reply.content_type,
            [next = std::move(reply.stream)](std::size_t, httplib::DataSink& sink) {
              const std::string chunk = next();
              return !chunk.empty() && sink.write(chunk.data(), chunk.size());
            });
      } else if (reply.status == 200) {
        out.set_content(std::move(reply.body), reply.content_type);
      }
    });
  }

  int Bind(const std::string& host, int port) override {
    if (port == 0) return http_.bind_to_any_port(host.c_str());
    return http_.bind_to_port(host.c_str(), port) ? port : -1;
  }

  void Listen() override { http_.listen_after_bind(); }
  void Stop() override { http_.stop(); }

 private:
  httplib::Server http_;
};

}  // namespace
}  // namespace lancer::serve

extern "C" __attribute__((visibility("default"))) lancer::serve::HttpServer*
lancer_new_http_server() {
  return new lancer::serve::HttplibServer();
}
