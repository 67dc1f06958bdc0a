// The answers of the language server: hover, definition, completion, symbols, formatting.
#include "serve/language_help.h"
#include "serve/lsp_server.h"

namespace lancer::serve {

using nlohmann::json;

namespace {

// LSP CompletionItemKind and SymbolKind values.
constexpr int kCompletionFunction = 3;
constexpr int kCompletionVariable = 6;
constexpr int kCompletionProperty = 10;
constexpr int kCompletionKeyword = 14;
constexpr int kSymbolFunction = 12;
constexpr int kSymbolVariable = 13;

std::string DefinitionHover(const Definition& definition) {
  switch (definition.kind) {
    case DefinitionKind::kProcedure:
      return "```lancer\n" + definition.signature + "\n```\nprocedure";
    case DefinitionKind::kFunction:
      return "```lancer\n" + definition.signature + "\n```\nfunction";
    case DefinitionKind::kParameter:
      return "```lancer\n" + definition.type + " " + definition.name + "\n```\nparameter";
    case DefinitionKind::kLoopVariable:
      return "```lancer\nfor " + definition.name + ": " + definition.type + "\n```\nloop variable";
    case DefinitionKind::kVariable:
      break;
  }
  const std::string type = definition.type.empty() ? "?" : definition.type;
  return "```lancer\nlet " + definition.name + ": " + type + "\n```\n" +
         (definition.top_level ? "top-level variable" : "local variable");
}

json Markdown(const std::string& text) { return {{"kind", "markdown"}, {"value", text}}; }

}  // namespace

json LspServer::Hover(const Document& document, std::uint32_t offset) const {
  const SymbolIndex& symbols = document.analysis.symbols;
  const IndexedToken* token = symbols.TokenAt(offset);
  if (!token) return nullptr;
  std::string text;
  if (const Include* include = symbols.IncludeAt(offset)) {
    text = "included file `" + IncludedPath(document.path, include->path) + "`";
  } else if (const Definition* definition = symbols.DefinitionNamedAt(offset)) {
    text = DefinitionHover(*definition);
  } else if (const Reference* reference = symbols.ReferenceAt(offset)) {
    const std::string name(token->text);
    if (reference->role == Reference::Role::kProperty) {
      text = PropertyHover(reference->block, name);
    } else if (reference->definition >= 0) {
      text = DefinitionHover(symbols.definitions()[reference->definition]);
    } else if (reference->role == Reference::Role::kCall) {
      text = FunctionHover(name);
    }
  } else if (lang::IsReservedWord(token->kind)) {
    text = KeywordHover(token->text);
  }
  if (text.empty()) return nullptr;
  return {{"contents", Markdown(text)}, {"range", Range(*document.lines, token->span)}};
}

json LspServer::GoToDefinition(const Document& document, std::uint32_t offset) const {
  const SymbolIndex& symbols = document.analysis.symbols;
  if (const Include* include = symbols.IncludeAt(offset)) {
    const json start = {{"line", 0}, {"character", 0}};
    return {{"uri", UriOfPath(IncludedPath(document.path, include->path))},
            {"range", {{"start", start}, {"end", start}}}};
  }
  const serve::Definition* definition = symbols.DefinitionNamedAt(offset);
  if (!definition) {
    const Reference* reference = symbols.ReferenceAt(offset);
    if (!reference || reference->definition < 0) return nullptr;
    definition = &symbols.definitions()[reference->definition];
  }
  return {{"uri", document.uri}, {"range", Range(*document.lines, definition->name_span)}};
}

json LspServer::Completion(const Document& document, std::uint32_t offset) const {
  const SymbolIndex& symbols = document.analysis.symbols;
  json items = json::array();
  // Sort keys keep the groups in order: properties, names, functions, keywords.
  if (const auto block = symbols.BlockAt(offset)) {
    for (const PropertyHelp& property : PropertiesHelp(*block)) {
      items.push_back({{"label", property.name},
                       {"kind", kCompletionProperty},
                       {"detail", property.detail},
                       {"documentation", property.documentation},
                       {"sortText", "0" + property.name}});
    }
  }
  for (const serve::Definition* definition : symbols.VisibleAt(offset)) {
    const bool procedure = IsCallable(definition->kind);
    items.push_back({{"label", definition->name},
                     {"kind", procedure ? kCompletionFunction : kCompletionVariable},
                     {"detail", procedure ? definition->signature : definition->type},
                     {"sortText", "1" + definition->name}});
  }
  for (std::string_view function : FunctionNames()) {
    items.push_back({{"label", function},
                     {"kind", kCompletionFunction},
                     {"detail", FunctionSignature(function)},
                     {"sortText", "2" + std::string(function)}});
  }
  for (std::string_view keyword : Keywords()) {
    items.push_back({{"label", keyword},
                     {"kind", kCompletionKeyword},
                     {"detail", KeywordHover(keyword)},
                     {"sortText", "3" + std::string(keyword)}});
  }
  return items;
}

json LspServer::Symbols(const Document& document) const {
  json symbols = json::array();
  for (const serve::Definition& definition : document.analysis.symbols.definitions()) {
    if (definition.name.empty()) continue;
    const bool procedure = IsCallable(definition.kind);
    if (!procedure && !(definition.kind == DefinitionKind::kVariable && definition.top_level))
      continue;
    symbols.push_back({{"name", definition.name},
                       {"kind", procedure ? kSymbolFunction : kSymbolVariable},
                       {"detail", procedure ? definition.signature : definition.type},
                       {"range", Range(*document.lines, definition.whole)},
                       {"selectionRange", Range(*document.lines, definition.name_span)}});
  }
  return symbols;
}

json LspServer::Formatting(const Document& document) const {
  const std::optional<std::string> formatted = formatter_(document.text);
  if (!formatted || *formatted == document.text) return json::array();
  // One edit replacing the whole text.
  const auto end = static_cast<std::uint32_t>(document.text.size());
  return json::array({{{"range", Range(*document.lines, {0, end})}, {"newText", *formatted}}});
}

}  // namespace lancer::serve
