#pragma once

#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "lang/limits.h"
#include "serve/analysis.h"
#include "serve/text_position.h"

namespace lancer::serve {

// Formats a scene's text; nullopt when it cannot (the text does not parse).
using Formatter = std::function<std::optional<std::string>(const std::string& text)>;

// One open document: its text as the editor has it, and what the front end makes of it.
struct Document {
  std::string uri;
  std::string path;  // the file the URI names, as the diagnostics name it
  std::string text;
  Analysis analysis;
  std::unique_ptr<LineIndex> lines;  // into `text`
};

// A Language Server Protocol server: reads JSON-RPC messages framed by Content-Length headers
// from `in`, answers on `out`. Full-text synchronisation; positions in UTF-16 code units.
class LspServer {
 public:
  LspServer(std::istream& in, std::ostream& out, lang::Limits limits, Formatter formatter);
  // Serves until 'exit' or the end of the input; the exit status the protocol asks for
  // (0 after 'shutdown', 1 otherwise).
  int Run();
  // Handles one message (public for the tests).
  void Handle(const nlohmann::json& message);

 private:
  bool Read(std::string& body);
  void Send(const nlohmann::json& message);
  void Reply(const nlohmann::json& id, nlohmann::json result);
  void ReplyError(const nlohmann::json& id, int code, const std::string& message);
  void Request(const std::string& method, const nlohmann::json& id, const nlohmann::json& params);
  void Notification(const std::string& method, const nlohmann::json& params);
  nlohmann::json Capabilities() const;
  void Update(const std::string& uri, std::string text);
  void PublishDiagnostics(const Document& document);
  Document* Find(const nlohmann::json& params);

  nlohmann::json Hover(const Document& document, std::uint32_t offset) const;
  nlohmann::json GoToDefinition(const Document& document, std::uint32_t offset) const;
  nlohmann::json Completion(const Document& document, std::uint32_t offset) const;
  nlohmann::json Symbols(const Document& document) const;
  nlohmann::json Formatting(const Document& document) const;

  std::istream& in_;
  std::ostream& out_;
  lang::Limits limits_;
  Formatter formatter_;
  std::map<std::string, std::unique_ptr<Document>> documents_;
  bool shutdown_ = false;
  bool exit_ = false;
};

// An LSP range for a byte span.
nlohmann::json Range(const LineIndex& lines, lang::Span span);

// The path of a file: URI ("file:///a%20b.scn" -> "/a b.scn"), or empty for another scheme.
std::string PathOfUri(const std::string& uri);
// The file: URI of an absolute path.
std::string UriOfPath(const std::string& path);

}  // namespace lancer::serve
