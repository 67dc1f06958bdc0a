#include "serve/http_server.h"

#include "base/modules.h"

namespace lancer::serve {

std::unique_ptr<HttpServer> MakeHttpServer(std::string& error) {
  using Factory = HttpServer* (*)();
  void* entry = base::ModuleEntry("lancer-http.so", "lancer_new_http_server", error);
  if (entry == nullptr) return nullptr;
  return std::unique_ptr<HttpServer>(reinterpret_cast<Factory>(entry)());
}

}  // namespace lancer::serve
