#include "serve/lsp_server.h"

#include <istream>
#include <ostream>

#include "lang/source.h"

namespace lancer::serve {

using nlohmann::json;

namespace {

// JSON-RPC error codes.
constexpr int kParseError = -32700;
constexpr int kInvalidRequest = -32600;
constexpr int kMethodNotFound = -32601;
constexpr int kInvalidParams = -32602;

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

json Range(const LineIndex& lines, lang::Span span) {
  const Utf16Position begin = lines.ToPosition(span.begin);
  const Utf16Position end = lines.ToPosition(span.end);
  return {{"start", {{"line", begin.line}, {"character", begin.character}}},
          {"end", {{"line", end.line}, {"character", end.character}}}};
}

std::string PathOfUri(const std::string& uri) {
  constexpr std::string_view kScheme = "file://";
  if (uri.compare(0, kScheme.size(), kScheme) != 0) return {};
  std::string path;
  for (std::size_t i = kScheme.size(); i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && HexValue(uri[i + 1]) >= 0 &&
        HexValue(uri[i + 2]) >= 0) {
      path += static_cast<char>(HexValue(uri[i + 1]) * 16 + HexValue(uri[i + 2]));
      i += 2;
    } else {
      path += uri[i];
    }
  }
  return path;
}

std::string UriOfPath(const std::string& path) {
  static const char* kHex = "0123456789ABCDEF";
  std::string uri = "file://";
  for (unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      uri += static_cast<char>(c);
    } else {
      uri += '%';
      uri += kHex[c >> 4];
      uri += kHex[c & 15];
    }
  }
  return uri;
}

LspServer::LspServer(std::istream& in, std::ostream& out, lang::Limits limits, Formatter formatter)
    : in_(in), out_(out), limits_(limits), formatter_(std::move(formatter)) {}

int LspServer::Run() {
  std::string body;
  while (!exit_ && Read(body)) {
    json message = json::parse(body, nullptr, /*allow_exceptions=*/false);
    if (message.is_discarded()) {
      ReplyError(nullptr, kParseError, "the message is not JSON");
      continue;
    }
    Handle(message);
  }
  return shutdown_ ? 0 : 1;
}

// Reads one message: headers up to an empty line, then Content-Length bytes.
bool LspServer::Read(std::string& body) {
  std::string line;
  std::size_t length = 0;
  bool has_length = false;
  while (std::getline(in_, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) {
      if (!has_length) continue;  // a stray blank line between messages
      body.resize(length);
      in_.read(body.data(), static_cast<std::streamsize>(length));
      return static_cast<std::size_t>(in_.gcount()) == length;
    }
    constexpr std::string_view kLength = "Content-Length:";
    if (line.compare(0, kLength.size(), kLength) == 0) {
      length = std::strtoull(line.c_str() + kLength.size(), nullptr, 10);
      has_length = length < (std::size_t{1} << 31);
    }
  }
  return false;
}

void LspServer::Send(const json& message) {
  const std::string body = message.dump(-1, ' ', false, json::error_handler_t::replace);
  out_ << "Content-Length: " << body.size() << "\r\n\r\n" << body;
  out_.flush();
}

void LspServer::Reply(const json& id, json result) {
  Send({{"jsonrpc", "2.0"}, {"id", id}, {"result", std::move(result)}});
}

void LspServer::ReplyError(const json& id, int code, const std::string& message) {
  Send({{"jsonrpc", "2.0"}, {"id", id}, {"error", {{"code", code}, {"message", message}}}});
}

void LspServer::Handle(const json& message) {
  if (!message.is_object() || !message.contains("method") || !message["method"].is_string()) {
    // A response to a request of ours (we send none) or garbage.
    if (message.is_object() && message.contains("id") && !message.contains("result") &&
        !message.contains("error"))
      ReplyError(message["id"], kInvalidRequest, "a request needs a method");
    return;
  }
  const std::string method = message["method"];
  const json params = message.value("params", json::object());
  try {
    if (message.contains("id")) {
      Request(method, message["id"], params);
    } else {
      Notification(method, params);
    }
  } catch (const json::exception& error) {
    if (message.contains("id"))
      ReplyError(message["id"], kInvalidParams, std::string("bad parameters: ") + error.what());
  }
}

void LspServer::Request(const std::string& method, const json& id, const json& params) {
  if (method == "initialize") return Reply(id, Capabilities());
  if (method == "shutdown") {
    shutdown_ = true;
    return Reply(id, nullptr);
  }
  const bool document_request = method.rfind("textDocument/", 0) == 0;
  Document* document = document_request ? Find(params) : nullptr;
  if (document_request && !document) return Reply(id, nullptr);  // not open: nothing known
  const auto offset = [&] {
    return document->lines->ToOffset({params.at("position").at("line").get<int>(),
                                      params.at("position").at("character").get<int>()});
  };
  if (method == "textDocument/hover") return Reply(id, Hover(*document, offset()));
  if (method == "textDocument/definition") return Reply(id, GoToDefinition(*document, offset()));
  if (method == "textDocument/completion") return Reply(id, Completion(*document, offset()));
  if (method == "textDocument/documentSymbol") return Reply(id, Symbols(*document));
  if (method == "textDocument/formatting" && formatter_) return Reply(id, Formatting(*document));
  ReplyError(id, shutdown_ ? kInvalidRequest : kMethodNotFound,
             "unsupported method '" + method + "'");
}

void LspServer::Notification(const std::string& method, const json& params) {
  if (method == "exit") {
    exit_ = true;
  } else if (method == "textDocument/didOpen") {
    const json& item = params.at("textDocument");
    Update(item.at("uri"), item.at("text"));
  } else if (method == "textDocument/didChange") {
    const json& changes = params.at("contentChanges");
    if (changes.empty()) return;
    const std::string uri = params.at("textDocument").at("uri");
    Document* document = Find(params);
    std::string text = document ? document->text : std::string();
    for (const json& change : changes) {
      if (!change.contains("range")) {
        text = change.at("text");
        continue;
      }
      // An incremental change, though we ask for full ones: apply it all the same.
      const LineIndex lines(text);
      const json& range = change["range"];
      const std::uint32_t begin = lines.ToOffset(
          {range["start"]["line"].get<int>(), range["start"]["character"].get<int>()});
      const std::uint32_t end =
          lines.ToOffset({range["end"]["line"].get<int>(), range["end"]["character"].get<int>()});
      text.replace(begin, end >= begin ? end - begin : 0, change.at("text").get<std::string>());
    }
    Update(uri, std::move(text));
  } else if (method == "textDocument/didClose") {
    const std::string uri = params.at("textDocument").at("uri");
    documents_.erase(uri);
    Send({{"jsonrpc", "2.0"},
          {"method", "textDocument/publishDiagnostics"},
          {"params", {{"uri", uri}, {"diagnostics", json::array()}}}});
  }
}

json LspServer::Capabilities() const {
  json capabilities = {
      {"positionEncoding", "utf-16"},
      {"textDocumentSync", {{"openClose", true}, {"change", 1}}},
      {"hoverProvider", true},
      {"definitionProvider", true},
      {"completionProvider", {{"triggerCharacters", json::array()}}},
      {"documentSymbolProvider", true},
  };
  if (formatter_) capabilities["documentFormattingProvider"] = true;
  return {{"capabilities", capabilities},
          {"serverInfo", {{"name", "lancer"}, {"version", "0.1.0"}}}};
}

Document* LspServer::Find(const json& params) {
  const auto it = documents_.find(params.at("textDocument").at("uri").get<std::string>());
  return it == documents_.end() ? nullptr : it->second.get();
}

void LspServer::Update(const std::string& uri, std::string text) {
  auto document = std::make_unique<Document>();
  document->uri = uri;
  document->path = PathOfUri(uri);
  if (document->path.empty()) document->path = uri;
  document->text = std::move(text);
  document->lines = std::make_unique<LineIndex>(document->text);
  const lang::SourceFile source(document->path, document->text);
  AnalyseOptions options;
  options.limits = limits_;
  options.keep_scene = false;
  document->analysis = Analyse(source, options);
  PublishDiagnostics(*document);
  documents_[uri] = std::move(document);
}

void LspServer::PublishDiagnostics(const Document& document) {
  json diagnostics = json::array();
  for (const lang::Diagnostic& d : document.analysis.diagnostics) {
    json related = json::array();
    for (const lang::Note& note : d.notes) {
      related.push_back(
          {{"location", {{"uri", document.uri}, {"range", Range(*document.lines, note.span)}}},
           {"message", note.message}});
    }
    json diagnostic = {{"range", Range(*document.lines, d.span)},
                       {"severity", d.severity == lang::Severity::Error ? 1 : 2},
                       {"code", std::string(lang::KindName(d.kind))},
                       {"source", "lancer"},
                       {"message", d.message}};
    if (!related.empty()) diagnostic["relatedInformation"] = related;
    diagnostics.push_back(std::move(diagnostic));
  }
  Send({{"jsonrpc", "2.0"},
        {"method", "textDocument/publishDiagnostics"},
        {"params", {{"uri", document.uri}, {"diagnostics", diagnostics}}}});
}

}  // namespace lancer::serve
