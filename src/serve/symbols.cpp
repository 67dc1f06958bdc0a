#include "serve/symbols.h"

#include <algorithm>

#include "lang/diagnostic.h"
#include "lang/interner.h"
#include "lang/lexer.h"
#include "lang/parser.h"
#include "lang/properties.h"

namespace lancer::serve {

using lang::ObjectKind;
using lang::Span;
using lang::TokenKind;

namespace {

// The end of a scope whose construct is still open while the tokens are walked.
constexpr std::uint32_t kOpenScope = ~std::uint32_t{0};

bool EndsValue(TokenKind kind) {
  switch (kind) {
    case TokenKind::kIdentifier:
    case TokenKind::kInteger:
    case TokenKind::kFloat:
    case TokenKind::kRightParen:
    case TokenKind::kEnd:
    case TokenKind::kTrue:
    case TokenKind::kFalse:
    case TokenKind::kPi:
    case TokenKind::kString:
    case TokenKind::kRightBracket:
      return true;
    default:
      return false;
  }
}

// Where a value's tokens stop: a new statement, or the end of the block or file.
bool StartsStatement(TokenKind kind) {
  return lang::IsStatementStart(kind) || kind == TokenKind::kEnd || kind == TokenKind::kElse ||
         kind == TokenKind::kEof;
}

std::optional<ObjectKind> BlockKeyword(TokenKind kind) {
  switch (kind) {
    case TokenKind::kSphere:
      return ObjectKind::kSphere;
    case TokenKind::kPlane:
      return ObjectKind::kPlane;
    case TokenKind::kBox:
      return ObjectKind::kBox;
    case TokenKind::kLight:
      return ObjectKind::kLight;
    case TokenKind::kCamera:
      return ObjectKind::kCamera;
    case TokenKind::kCylinder:
      return ObjectKind::kCylinder;
    case TokenKind::kCone:
      return ObjectKind::kCone;
    case TokenKind::kDisc:
      return ObjectKind::kDisc;
    case TokenKind::kTorus:
      return ObjectKind::kTorus;
    case TokenKind::kTriangle:
      return ObjectKind::kTriangle;
    case TokenKind::kMesh:
      return ObjectKind::kMesh;
    default:
      return std::nullopt;
  }
}

// True for a property that takes no value (`fresnel`).
bool IsFlag(ObjectKind kind, std::string_view name) {
  static const lang::Interner names;
  for (const lang::PropertySpec& spec : lang::PropertiesOf(kind)) {
    if (names.Name(spec.name) == name) return spec.max_values == 0;
  }
  return false;
}

// The result type of a built-in function whatever its arguments; empty for those whose result
// follows their arguments (abs, min, max) and for names that are no built-in function.
std::string_view BuiltinResult(std::string_view name) {
  if (name == "floor" || name == "ceil" || name == "round") return "entier";
  if (name == "cross" || name == "normalize") return "vecteur";
  for (std::string_view f : {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sqrt", "exp",
                             "log", "pow", "dot", "length", "random", "noise"}) {
    if (f == name) return "flottant";
  }
  return {};
}

// Index of the token after the one that closes the bracket opened at `open`.
template <typename At>
std::size_t SkipGroup(const At& at, std::size_t open, std::size_t end) {
  int depth = 0;
  std::size_t k = open;
  for (; k < end; ++k) {
    const TokenKind kind = at(k).kind;
    depth += kind == TokenKind::kLeftParen || kind == TokenKind::kLeftBracket;
    depth -= kind == TokenKind::kRightParen || kind == TokenKind::kRightBracket;
    if (depth <= 0) return k + 1;
  }
  return k;
}

}  // namespace

// Walks the tokens once, keeping a stack of the open constructs, and records definitions,
// references and blocks.
class IndexBuilder {
 public:
  IndexBuilder(SymbolIndex& index, std::string_view text) : index_(index), text_(text) {}
  void Run();

 private:
  struct Open {
    enum class Kind { kProcedure, kIf, kFor, kObject, kTransform } kind;
    ObjectKind object{};
    std::uint32_t begin = 0;
    int procedure = -1;
    int paren = 0;
    bool expect_property = true;
    std::vector<int> owned;  // definitions whose scope ends with this construct
  };
  struct PendingLet {
    int definition;
    std::size_t depth;
    int paren;
    std::size_t value_begin;  // token index
  };

  void Lex();
  const IndexedToken& At(std::size_t i) const;
  void Step();
  void FinishLets();
  void Procedure(bool function);
  void Parameters(int procedure_index);
  void For();
  void Let();
  void Identifier();
  void Close(std::uint32_t end);
  void Own(int definition);
  void CloseOwned(Open& open, std::uint32_t end);
  std::string InferType(std::size_t begin, std::size_t end, std::uint32_t offset) const;
  std::string_view TypeOfName(std::size_t k, std::uint32_t offset) const;
  void ResolveReferences();

  SymbolIndex& index_;
  std::string_view text_;
  std::vector<Open> stack_;
  std::vector<int> top_owned_;
  std::vector<PendingLet> pending_;
  std::size_t i_ = 0;
  int paren_ = 0;
};

void IndexBuilder::Lex() {
  lang::Interner interner;
  lang::DiagnosticSink sink;  // the checker reports the errors; the index only needs tokens
  // The copy also gives the lexer the NUL byte it reads up to.
  index_.text_ = std::make_unique<const std::string>(text_);
  text_ = *index_.text_;
  lang::Lexer lexer(text_, interner, sink, 1u << 20);
  for (;;) {
    const lang::Token token = lexer.Next();
    index_.tokens_.push_back({token.kind, token.span,
                              text_.substr(token.span.begin, token.span.end - token.span.begin)});
    if (token.kind == TokenKind::kEof) break;
  }
}

const IndexedToken& IndexBuilder::At(std::size_t i) const {
  return index_.tokens_[std::min(i, index_.tokens_.size() - 1)];
}

void IndexBuilder::Run() {
  Lex();
  for (i_ = 0; i_ < index_.tokens_.size(); ++i_) {
    FinishLets();
    Step();
  }
  const auto end = static_cast<std::uint32_t>(text_.size());
  // A block still open at the end of the text holds a cursor placed at its very end.
  while (!stack_.empty()) Close(end + 1);
  for (int definition : top_owned_) index_.definitions_[definition].scope.end = end + 1;
  ResolveReferences();
}

void IndexBuilder::Step() {
  const IndexedToken& token = At(i_);
  if (auto object = BlockKeyword(token.kind)) {
    stack_.push_back({Open::Kind::kObject, *object, token.span.begin, -1, paren_, true, {}});
    return;
  }
  switch (token.kind) {
    case TokenKind::kProc:
      return Procedure(false);
    case TokenKind::kFunc:
      return Procedure(true);
    case TokenKind::kFor:
      return For();
    case TokenKind::kInclude:
      if (At(i_ + 1).kind == TokenKind::kString) {
        ++i_;
        const std::string_view quoted = At(i_).text;
        const std::size_t length =
            quoted.size() >= 2 && quoted.back() == '"' ? quoted.size() - 2 : quoted.size() - 1;
        index_.includes_.push_back({std::string(quoted.substr(1, length)), At(i_).span});
      }
      return;
    case TokenKind::kLet:
      return Let();
    case TokenKind::kIdentifier:
      return Identifier();
    case TokenKind::kIf:
      stack_.push_back({Open::Kind::kIf, {}, token.span.begin, -1, paren_, false, {}});
      return;
    case TokenKind::kTranslate:
    case TokenKind::kRotate:
    case TokenKind::kScale:
    case TokenKind::kUnion:
    case TokenKind::kIntersection:
    case TokenKind::kDifference:
      stack_.push_back({Open::Kind::kTransform, {}, token.span.begin, -1, paren_, false, {}});
      return;
    case TokenKind::kElse:
      // The lets of the 'then' branch end here.
      if (!stack_.empty() && stack_.back().kind == Open::Kind::kIf)
        CloseOwned(stack_.back(), token.span.begin);
      return;
    case TokenKind::kEnd:
      if (!stack_.empty()) Close(token.span.end);
      return;
    case TokenKind::kLeftParen:
    case TokenKind::kLeftBracket:
      ++paren_;
      return;
    case TokenKind::kRightParen:
    case TokenKind::kRightBracket:
      paren_ = std::max(0, paren_ - 1);
      return;
    default:
      return;
  }
}

// A let's value ends where the next statement of its block starts.
void IndexBuilder::FinishLets() {
  const IndexedToken& token = At(i_);
  while (!pending_.empty()) {
    const PendingLet& let = pending_.back();
    const bool same_level = stack_.size() == let.depth && paren_ == let.paren;
    const bool starts =
        StartsStatement(token.kind) || (token.kind == TokenKind::kIdentifier &&
                                        i_ > let.value_begin && EndsValue(At(i_ - 1).kind));
    if (!(same_level && starts) && token.kind != TokenKind::kEof) return;
    Definition& definition = index_.definitions_[let.definition];
    const std::uint32_t value_end = i_ > 0 ? At(i_ - 1).span.end : 0;
    definition.whole.end = value_end;
    definition.scope.begin = value_end;
    definition.type = InferType(let.value_begin, i_, definition.whole.begin);
    pending_.pop_back();
  }
}

// procedure = "proc" IDENT "(" parameters ")" ; function = "func" IDENT "(" parameters ")" ":" type
void IndexBuilder::Procedure(bool function) {
  const std::uint32_t begin = At(i_).span.begin;
  const DefinitionKind kind = function ? DefinitionKind::kFunction : DefinitionKind::kProcedure;
  Definition procedure{kind, "", {}, {begin, begin}, {0, 0}, "", "", true};
  if (At(i_ + 1).kind == TokenKind::kIdentifier) {
    ++i_;
    procedure.name = std::string(At(i_).text);
    procedure.name_span = At(i_).span;
  }
  // A procedure is visible in the whole file; a function from its definition on.
  procedure.scope = {function ? begin : 0, static_cast<std::uint32_t>(text_.size()) + 1};
  procedure.signature = std::string(function ? "func " : "proc ") + procedure.name + "(";
  const int procedure_index = static_cast<int>(index_.definitions_.size());
  index_.definitions_.push_back(procedure);
  stack_.push_back({Open::Kind::kProcedure, {}, begin, procedure_index, paren_, false, {}});
  if (At(i_ + 1).kind == TokenKind::kLeftParen) {
    ++i_;
    Parameters(procedure_index);
  }
  Definition& defined = index_.definitions_[procedure_index];
  defined.signature += ")";
  if (function && At(i_ + 1).kind == TokenKind::kColon &&
      At(i_ + 2).kind == TokenKind::kIdentifier) {
    defined.type = std::string(CanonicalType(At(i_ + 2).text));
    defined.signature += " : " + std::string(At(i_ + 2).text);
    i_ += 2;
  }
  // The parameters are visible from the end of the header.
  for (int owned : stack_.back().owned) {
    index_.definitions_[owned].scope.begin = At(i_).span.end;
  }
}

// parameter = type IDENT, separated by commas, up to ')'.
void IndexBuilder::Parameters(int procedure_index) {
  std::string signature;
  while (At(i_ + 1).kind == TokenKind::kIdentifier && At(i_ + 2).kind == TokenKind::kIdentifier) {
    const IndexedToken& type = At(i_ + 1);
    const IndexedToken& name = At(i_ + 2);
    signature +=
        (signature.empty() ? "" : ", ") + std::string(type.text) + " " + std::string(name.text);
    Own(static_cast<int>(index_.definitions_.size()));
    index_.definitions_.push_back({DefinitionKind::kParameter,
                                   std::string(name.text),
                                   name.span,
                                   Join(type.span, name.span),
                                   {name.span.end, kOpenScope},
                                   std::string(CanonicalType(type.text)),
                                   "",
                                   false});
    i_ += 2;
    if (At(i_ + 1).kind != TokenKind::kComma) break;
    ++i_;
  }
  if (At(i_ + 1).kind == TokenKind::kRightParen) ++i_;
  index_.definitions_[procedure_index].signature += signature;
}

// for IDENT = A to B [step S] [do]: the variable is an entier when the header has no flottant.
void IndexBuilder::For() {
  const std::uint32_t begin = At(i_).span.begin;
  stack_.push_back({Open::Kind::kFor, {}, begin, -1, paren_, false, {}});
  if (At(i_ + 1).kind != TokenKind::kIdentifier) return;
  ++i_;
  const IndexedToken& name = At(i_);
  // The header ends with its line or at 'do'.
  const std::size_t line_end = std::min(text_.find('\n', name.span.end), text_.size());
  std::size_t header_end = i_ + 1;
  while (At(header_end).kind != TokenKind::kEof && At(header_end).span.begin < line_end &&
         At(header_end).text != "do")
    ++header_end;
  const std::string type = InferType(i_ + 1, header_end, begin);
  Own(static_cast<int>(index_.definitions_.size()));
  index_.definitions_.push_back({DefinitionKind::kLoopVariable,
                                 std::string(name.text),
                                 name.span,
                                 {begin, name.span.end},
                                 {name.span.end, kOpenScope},
                                 type == "flottant" ? "flottant" : "entier",
                                 "",
                                 false});
}

void IndexBuilder::Let() {
  const std::uint32_t begin = At(i_).span.begin;
  if (At(i_ + 1).kind != TokenKind::kIdentifier) return;
  ++i_;
  const int definition = static_cast<int>(index_.definitions_.size());
  index_.definitions_.push_back({DefinitionKind::kVariable,
                                 std::string(At(i_).text),
                                 At(i_).span,
                                 {begin, At(i_).span.end},
                                 {At(i_).span.end, kOpenScope},
                                 "",
                                 "",
                                 stack_.empty()});
  Own(definition);
  if (At(i_ + 1).kind == TokenKind::kAssign) ++i_;
  pending_.push_back({definition, stack_.size(), paren_, i_ + 1});
}

void IndexBuilder::Identifier() {
  if (i_ > 0 && At(i_ - 1).kind == TokenKind::kDot) return;  // '.x' names a component
  Open* block = stack_.empty() ? nullptr : &stack_.back();
  const bool in_block = block && block->kind == Open::Kind::kObject && block->paren == paren_;
  Reference reference{Reference::Role::kName, i_, -1, {}};
  if (in_block && (block->expect_property || EndsValue(At(i_ - 1).kind))) {
    // The first value follows its property's name, unless that property is a flag.
    const bool after_property = !index_.references_.empty() &&
                                index_.references_.back().token == i_ - 1 &&
                                index_.references_.back().role == Reference::Role::kProperty &&
                                !IsFlag(block->object, At(i_ - 1).text);
    if (!after_property) {
      reference.role = Reference::Role::kProperty;
      reference.block = block->object;
      block->expect_property = false;
      index_.references_.push_back(reference);
      return;
    }
  }
  if (At(i_ + 1).kind == TokenKind::kLeftParen) reference.role = Reference::Role::kCall;
  index_.references_.push_back(reference);
}

void IndexBuilder::Own(int definition) {
  if (stack_.empty()) {
    top_owned_.push_back(definition);
  } else {
    stack_.back().owned.push_back(definition);
  }
}

void IndexBuilder::CloseOwned(Open& open, std::uint32_t end) {
  const auto text_end = static_cast<std::uint32_t>(text_.size());
  for (int definition : open.owned)
    index_.definitions_[definition].scope.end = std::min(end, text_end + 1);
  open.owned.clear();
}

void IndexBuilder::Close(std::uint32_t end) {
  Open& open = stack_.back();
  CloseOwned(open, end);
  if (open.kind == Open::Kind::kProcedure)
    index_.definitions_[open.procedure].whole.end =
        std::min(end, static_cast<std::uint32_t>(text_.size()));
  if (open.kind == Open::Kind::kObject) index_.blocks_.push_back({open.object, {open.begin, end}});
  stack_.pop_back();
}

// The type of a let's value from its tokens: an object if it builds or names one, a booleen
// if it compares or uses logic, a vecteur if any part is, a flottant if any part is, else an
// entier.
std::string IndexBuilder::InferType(std::size_t begin, std::size_t end,
                                    std::uint32_t offset) const {
  bool boolean = false, vector = false, floating = false, integer = false, text = false;
  const auto note = [&](std::string_view type) {
    if (type == "objet") return false;
    boolean |= type == "booleen";
    vector |= type == "vecteur";
    floating |= type == "flottant";
    integer |= type == "entier";
    text |= type == "chaine";
    return true;
  };
  for (std::size_t k = begin; k < end; ++k) {
    const IndexedToken& token = At(k);
    switch (token.kind) {
      case TokenKind::kSphere:
      case TokenKind::kPlane:
      case TokenKind::kBox:
      case TokenKind::kLight:
      case TokenKind::kTranslate:
      case TokenKind::kRotate:
      case TokenKind::kScale:
      case TokenKind::kCylinder:
      case TokenKind::kCone:
      case TokenKind::kDisc:
      case TokenKind::kTorus:
      case TokenKind::kTriangle:
      case TokenKind::kUnion:
      case TokenKind::kIntersection:
      case TokenKind::kDifference:
      case TokenKind::kMesh:
        return "objet";
      case TokenKind::kEqual:
      case TokenKind::kNotEqual:
      case TokenKind::kLess:
      case TokenKind::kLessEqual:
      case TokenKind::kGreater:
      case TokenKind::kGreaterEqual:
      case TokenKind::kAnd:
      case TokenKind::kOr:
      case TokenKind::kNot:
      case TokenKind::kBang:
      case TokenKind::kAmpAmp:
      case TokenKind::kPipePipe:
      case TokenKind::kTrue:
      case TokenKind::kFalse:
        boolean = true;
        break;
      case TokenKind::kFloat:
      case TokenKind::kSlash:
      case TokenKind::kPi:
        floating = true;
        break;
      case TokenKind::kInteger:
        integer = true;
        break;
      case TokenKind::kString:
        text = true;
        break;
      case TokenKind::kLeftBracket:
        vector = true;
        k = SkipGroup([this](std::size_t i) -> const IndexedToken& { return At(i); }, k, end) - 1;
        break;
      case TokenKind::kDot:
        floating = true;  // a component: .x .y .z
        break;
      case TokenKind::kIdentifier:
        if (!note(TypeOfName(k, offset))) return "objet";
        if (At(k + 1).kind == TokenKind::kLeftParen && !BuiltinResult(token.text).empty())
          k = SkipGroup([this](std::size_t i) -> const IndexedToken& { return At(i); }, k + 1,
                        end) -
              1;
        break;
      default:
        break;
    }
  }
  if (boolean) return "booleen";
  if (text) return "chaine";
  if (vector) return "vecteur";
  if (floating) return "flottant";
  return integer ? "entier" : "";
}

// The type a name at token k contributes to an expression: a call's result, a variable's type
// (not a vector's when a component of it is taken).
std::string_view IndexBuilder::TypeOfName(std::size_t k, std::uint32_t offset) const {
  const IndexedToken& token = At(k);
  if (At(k + 1).kind == TokenKind::kLeftParen) {
    const std::string_view builtin = BuiltinResult(token.text);
    if (!builtin.empty()) return builtin;
    for (const Definition& d : index_.definitions_) {
      if (d.kind == DefinitionKind::kFunction && d.name == token.text) return d.type;
    }
    return {};
  }
  if (At(k + 1).kind == TokenKind::kDot) return "flottant";
  const Definition* best = nullptr;
  for (const Definition& d : index_.definitions_) {
    if (d.name != token.text || IsCallable(d.kind)) continue;
    if (d.scope.begin > offset || d.scope.end < offset) continue;
    if (!best || d.name_span.begin > best->name_span.begin) best = &d;
  }
  return best ? std::string_view(best->type) : std::string_view();
}

void IndexBuilder::ResolveReferences() {
  for (Reference& reference : index_.references_) {
    if (reference.role == Reference::Role::kProperty) continue;
    const IndexedToken& token = index_.tokens_[reference.token];
    if (reference.role == Reference::Role::kCall) {
      for (std::size_t d = 0; d < index_.definitions_.size(); ++d) {
        const Definition& definition = index_.definitions_[d];
        if (IsCallable(definition.kind) && definition.name == token.text) {
          reference.definition = static_cast<int>(d);
          break;
        }
      }
      continue;
    }
    const Definition* definition = index_.Resolve(token.text, token.span.begin);
    if (definition) reference.definition = static_cast<int>(definition - &index_.definitions_[0]);
  }
}

SymbolIndex SymbolIndex::Build(std::string_view text) {
  SymbolIndex index;
  IndexBuilder(index, text).Run();
  return index;
}

const IndexedToken* SymbolIndex::TokenAt(std::uint32_t offset) const {
  // The token under the offset; else the one that ends right at it (a cursor after a word).
  auto it = std::upper_bound(tokens_.begin(), tokens_.end(), offset,
                             [](std::uint32_t o, const IndexedToken& t) { return o < t.span.end; });
  if (it != tokens_.end() && it->kind != TokenKind::kEof && it->span.begin <= offset) return &*it;
  if (it != tokens_.begin() && std::prev(it)->span.end == offset) return &*std::prev(it);
  return nullptr;
}

const Reference* SymbolIndex::ReferenceAt(std::uint32_t offset) const {
  const IndexedToken* token = TokenAt(offset);
  if (!token) return nullptr;
  const std::size_t index = static_cast<std::size_t>(token - tokens_.data());
  for (const Reference& reference : references_) {
    if (reference.token == index) return &reference;
  }
  return nullptr;
}

const Definition* SymbolIndex::DefinitionNamedAt(std::uint32_t offset) const {
  for (const Definition& definition : definitions_) {
    if (definition.name_span.begin <= offset && offset <= definition.name_span.end &&
        definition.name_span.end > definition.name_span.begin)
      return &definition;
  }
  return nullptr;
}

const Definition* SymbolIndex::Resolve(std::string_view name, std::uint32_t offset) const {
  const Definition* best = nullptr;
  for (const Definition& definition : definitions_) {
    if (definition.name != name || IsCallable(definition.kind)) continue;
    if (offset < definition.scope.begin || offset >= definition.scope.end) continue;
    if (!best || definition.name_span.begin > best->name_span.begin) best = &definition;
  }
  return best;
}

std::vector<const Definition*> SymbolIndex::VisibleAt(std::uint32_t offset) const {
  std::vector<const Definition*> visible;
  for (const Definition& definition : definitions_) {
    if (definition.name.empty()) continue;
    if (definition.kind == DefinitionKind::kProcedure) {
      visible.push_back(&definition);
    } else if (definition.kind == DefinitionKind::kFunction) {
      if (definition.scope.begin <= offset) visible.push_back(&definition);
    } else if (Resolve(definition.name, offset) == &definition) {
      visible.push_back(&definition);
    }
  }
  std::reverse(visible.begin(), visible.end());
  return visible;
}

std::optional<ObjectKind> SymbolIndex::BlockAt(std::uint32_t offset) const {
  const BlockRange* best = nullptr;
  for (const BlockRange& block : blocks_) {
    if (block.span.begin < offset && offset < block.span.end &&
        (!best || block.span.begin > best->span.begin))
      best = &block;
  }
  if (!best) return std::nullopt;
  return best->kind;
}

const Include* SymbolIndex::IncludeAt(std::uint32_t offset) const {
  for (const Include& include : includes_) {
    if (include.span.begin <= offset && offset <= include.span.end) return &include;
  }
  return nullptr;
}

bool IsCallable(DefinitionKind kind) {
  return kind == DefinitionKind::kProcedure || kind == DefinitionKind::kFunction;
}

std::string_view CanonicalType(std::string_view type) {
  constexpr std::string_view kSpellings[][2] = {{"object", "objet"},  {"float", "flottant"},
                                                {"int", "entier"},    {"bool", "booleen"},
                                                {"string", "chaine"}, {"vector", "vecteur"}};
  for (const auto& spelling : kSpellings) {
    if (spelling[0] == type) return spelling[1];
  }
  return type;
}

}  // namespace lancer::serve
