#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lang/ast.h"
#include "lang/source.h"
#include "lang/token.h"

namespace lancer::serve {

enum class DefinitionKind { kProcedure, kFunction, kParameter, kVariable, kLoopVariable };

// A name the scene defines: a procedure, a function, a parameter, a `let` or a loop variable.
struct Definition {
  DefinitionKind kind;
  std::string name;
  lang::Span name_span;
  lang::Span
      whole;  // the procedure from 'proc' to its 'end', the let from 'let' to its value's end
  lang::Span scope;  // where the name is visible
  // A parameter's declared type, a function's result, a let's or a loop variable's inferred
  // type (canonical: "flottant", not "float"); empty when unknown.
  std::string type;
  std::string signature;  // "proc repeat(objet o, flottant dx)", "func f(entier n) : entier"
  bool top_level = false;
};

// One token of the text, as the index saw it.
struct IndexedToken {
  lang::TokenKind kind;
  lang::Span span;
  std::string_view text;  // into the index's own copy of the text
};

// An `include "file"` statement.
struct Include {
  std::string path;  // as written (escapes are not decoded)
  lang::Span span;   // of the string, quotes included
};

// An identifier in use: a variable, a call, or a property name of a block.
struct Reference {
  enum class Role { kName, kCall, kProperty } role;
  std::size_t token;         // index in tokens()
  int definition = -1;       // index in definitions(), -1 when unresolved or built in
  lang::ObjectKind block{};  // for a property: the block it belongs to
};

// Names, scopes and blocks of a scene, read from its tokens alone, so that it works on text
// the parser rejects (while the user types) and does not depend on the syntax tree's shape.
class SymbolIndex {
 public:
  static SymbolIndex Build(std::string_view text);

  const std::vector<Definition>& definitions() const { return definitions_; }
  const std::vector<IndexedToken>& tokens() const { return tokens_; }
  const std::vector<Reference>& references() const { return references_; }
  const std::vector<Include>& includes() const { return includes_; }
  // The include whose string holds `offset`, if any.
  const Include* IncludeAt(std::uint32_t offset) const;

  // The token whose span contains `offset` (or ends at it), if any.
  const IndexedToken* TokenAt(std::uint32_t offset) const;
  // The reference or definition name at `offset`.
  const Reference* ReferenceAt(std::uint32_t offset) const;
  const Definition* DefinitionNamedAt(std::uint32_t offset) const;
  // The definition a name at `offset` resolves to (the innermost one whose scope holds it).
  const Definition* Resolve(std::string_view name, std::uint32_t offset) const;
  // Every definition visible at `offset`, innermost first, shadowed ones left out.
  std::vector<const Definition*> VisibleAt(std::uint32_t offset) const;
  // The innermost object or camera block open at `offset`, if the offset is inside one.
  std::optional<lang::ObjectKind> BlockAt(std::uint32_t offset) const;

 private:
  friend class IndexBuilder;
  struct BlockRange {
    lang::ObjectKind kind;
    lang::Span span;  // from its keyword to the end of its 'end' (or of the text)
  };

  // Owned through a pointer so that the tokens' views survive a move of the index.
  std::unique_ptr<const std::string> text_;
  std::vector<IndexedToken> tokens_;
  std::vector<Definition> definitions_;
  std::vector<Reference> references_;
  std::vector<BlockRange> blocks_;
  std::vector<Include> includes_;
};

// True for procedures and functions: the definitions a call names.
bool IsCallable(DefinitionKind kind);
// The canonical (French) spelling of a type name: "float" -> "flottant"; other text as is.
std::string_view CanonicalType(std::string_view type);

}  // namespace lancer::serve
