#pragma once

#include <initializer_list>
#include <vector>

#include "base/arena.h"
#include "lang/ast.h"
#include "lang/diagnostic.h"
#include "lang/interner.h"
#include "lang/lexer.h"
#include "lang/limits.h"
#include "lang/properties.h"

namespace lancer::lang {

struct FlatPut;   // lang/flat_put.h
class ScanAhead;  // lang/scan_ahead.h

// The type a type name ('flottant', 'float', 'vecteur', …) names; false for any other name.
bool TypeFromName(Symbol name, Type& type);
// Whether `kind` opens a block that 'end' closes ('sphere', 'if', 'proc', …): the parser's own
// list, which the formatter indents by.
bool IsBlockOpener(TokenKind kind);
// Whether `kind` begins a statement ('let', 'put', 'if', 'for', …): the parser's own list,
// where it resynchronises after an error and the editor support finds statement boundaries.
bool IsStatementStart(TokenKind kind);

// Recursive-descent parser with panic-mode recovery: after a syntax error it reports nothing
// more until it has resynchronised at a statement boundary, so one mistake gives one message.
// It hands out one top-level item at a time, so a caller can run and forget each statement.
class Parser {
 public:
  // Spans are offset by `base`, the file's offset among the files of one load (0: the first).
  Parser(std::string_view text, Interner& interner, DiagnosticSink& sink, const Limits& limits,
         std::uint32_t base = 0);

  // Nodes of the following items are allocated in `arena`.
  void SetArena(Arena* arena) { arena_ = arena; }
  // Parses the next top-level item; false at the end of the file.
  bool Next(TopLevel& item);
  // At a top-level 'put' of a block that ScanFlatPut reads (lang/flat_put.h): reads it into
  // `put` and moves past it, as Next would without a diagnostic. False, and nothing read,
  // otherwise (flat_put.cpp).
  bool NextFlatPut(FlatPut& put);
  // NextFlatPut's blocks read by `ahead` (null: none), on its thread.
  void SetScanAhead(ScanAhead* ahead) { ahead_ = ahead; }

 private:
  // Token stream.
  void Advance();
  bool Check(TokenKind kind) const { return current_.kind == kind; }
  bool Match(TokenKind kind);
  bool Expect(TokenKind kind, const char* context);
  bool AtLineStart() const;

  // Diagnostics.
  // Reports unless in panic mode; returns the diagnostic (for notes) or nullptr.
  Diagnostic* ErrorAt(DiagnosticKind kind, Span span, std::string message);
  Diagnostic* ErrorExpected(std::string_view what, const char* context);
  std::string Describe(const Token& token) const;
  void UnclosedBlock(Span opener, std::string_view name);
  // Misspelt keywords: when the identifier at current_ is a plausible typo of one of
  // `candidates`, reports "did you mean" and turns the token into that keyword, so that
  // parsing goes on as the user meant.
  bool Respell(std::initializer_list<TokenKind> candidates);
  // At a statement's start: a misspelt statement keyword (and 'end', 'else' in a block).
  void RespellStatementKeyword(bool in_block, bool allow_else);
  // Indentation-guided recovery (as rustc's for unclosed delimiters): an 'end' or 'else' that
  // starts a line left of the innermost open block's line and lines up with an enclosing
  // block belongs to that one. Reports the innermost block as the one never closed.
  struct OpenBlock {
    Span opener;
    std::string_view name;
    std::uint32_t indent;  // of the line that opens it (kUnknownIndent until needed)
    int object;            // the ObjectKind of an object block, or -1
  };
  // The name at current_ reads as a misspelt object or transform keyword ('sphre center').
  bool LooksLikeMisspeltBlock() const;
  void OpenBlockAt(Span opener, std::string_view name, int object = -1);
  void CloseBlock() { open_blocks_.pop_back(); }
  // True when the current 'end'/'else' closes an enclosing block (reported for the innermost
  // one; the blocks between give way silently): the caller stops without consuming it.
  bool BelongsToEnclosingBlock() {
    return (closing_for_ != kNoBlock || Check(TokenKind::kEnd) || Check(TokenKind::kElse)) &&
           EndLinesUpWithEnclosingBlock();
  }
  bool EndLinesUpWithEnclosingBlock();
  static constexpr std::uint32_t kUnknownIndent = ~std::uint32_t{0};
  std::uint32_t IndentOf(OpenBlock& block) const;
  std::uint32_t LineIndent(std::uint32_t offset) const;
  int LineOf(std::uint32_t offset) const;
  void Synchronize();
  void SkipToEnd();
  bool Enter();
  void Leave() { --depth_; }

  // Grammar.
  ProcDecl* ParseProcedure();
  bool ParseParameters(std::vector<Parameter>& parameters);
  bool ExpectName(const char* what, const char* context, Symbol& name, Span& span);
  Stmt* ParseStatement(bool top_level);
  List<Stmt*> ParseBlockBody(Span opener, std::string_view name, bool top_level, bool allow_else,
                             bool* stopped_at_else = nullptr);
  Expr* ParseExpression();
  Expr* ParseBinary(int min_precedence);
  Expr* ParseUnary();
  Expr* ParsePrimary();
  // The block after its keyword (at `opener`, the current token).
  Expr* ParseObject(ObjectKind kind, Span opener);
  Expr* ParseTransform(TransformKind kind);
  Expr* ParseCsg(shapes::CsgOperation operation);
  // `spec`: the block's property of that name, or nullptr.
  void ParseProperty(ObjectKind kind, const PropertySpec* spec, ObjectExpr& object);
  [[gnu::cold]] void ReportUnknownProperty(ObjectKind kind, Symbol name, Span span,
                                           ObjectExpr& object);
  // "; did you mean 'x'?" (or the name Lancer uses for another renderer's) for a property.
  std::string SuggestProperty(ObjectKind kind, Symbol name) const;
  // The token after current_ can start a value, on the same line.
  bool StartsValueOnSameLine() const;
  List<Expr*> ParseValueList();
  // One value of a list: a lone number is its literal, without the descent through the
  // precedence levels (most values of a scene are lone numbers).
  Expr* ParseValue();
  List<Expr*> ParseArguments();
  Expr* ErrorExpr(Span span);

  // Grammar of the extensions (parser_extensions.cpp).
  Stmt* ParseFor();
  Stmt* ParseReturn();
  Stmt* ParseInclude(bool top_level);
  // ": type" after a function's parameters; false after a reported error.
  bool ParseResultType(ProcDecl* function);
  Expr* ParseVector();
  // primary { "." ( "x" | "y" | "z" ) }
  Expr* ParsePostfix(Expr* expr);
  bool CheckWord(Symbol word) const {
    return current_.kind == TokenKind::kIdentifier && current_.symbol == word;
  }

  // Moves stack[mark…] into the arena as a list. The stacks are reused by every list, so
  // that parsing makes no heap allocation per node list.
  template <typename T>
  List<T> PopList(std::vector<T>& stack, std::size_t mark);
  template <typename T>
  T* Node(auto kind, Span span) {
    T* node = arena_->Make<T>();
    node->kind = kind;
    node->span = span;
    return node;
  }

  Lexer lexer_;
  Interner& interner_;
  DiagnosticSink& sink_;
  const Limits& limits_;
  std::string_view text_;
  std::uint32_t base_ = 0;
  // The character at a (global) offset of this file.
  char CharAt(std::uint32_t offset) const { return text_[offset - base_]; }
  // The source text of a span of this file.
  std::string_view TextOf(Span span) const {
    return text_.substr(span.begin - base_, span.end - span.begin);
  }
  Arena* arena_ = nullptr;
  ScanAhead* ahead_ = nullptr;
  Token current_;
  Token next_;
  std::uint32_t previous_end_ = 0;
  bool panic_ = false;
  bool nesting_reported_ = false;
  bool abandoned_ = false;
  bool reserved_name_ = false;  // ExpectName met a reserved word (and reported it)  // after
                                // nesting-too-deep: the rest of the file is skipped
  std::size_t depth_ = 0;
  std::vector<OpenBlock> open_blocks_;
  // The open block an indentation-matched 'end' belongs to (blocks inside it give way).
  static constexpr std::size_t kNoBlock = ~std::size_t{0};
  std::size_t closing_for_ = kNoBlock;
  // Stray 'else'/'then' at the top level: that many stray 'end's after them close nothing
  // and say nothing more.
  int stray_openers_ = 0;
  // Inside '<…>' written as a vector: '>' ends the values instead of comparing.
  int angle_vector_ = 0;
  std::vector<Expr*> expression_stack_;
  std::vector<Property> property_stack_;
  std::vector<Stmt*> statement_stack_;
};

}  // namespace lancer::lang
