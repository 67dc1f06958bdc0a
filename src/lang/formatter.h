#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "lang/diagnostic.h"
#include "lang/limits.h"

namespace lancer::lang {

// The canonical layout of a scene (`lancer fmt`, docs/language.md "Formatting"). It keeps
// every token and every line break the author chose, so the scene it describes is the same,
// and the seed's style of a short block on one line stays as written:
// - each line is indented by two spaces per level of the blocks and brackets opened on the
//   lines above it and still open ('end', 'else', ')' and ']' at the start of a line take it
//   back a level, and so does a 'then' that starts a line; what several openers on one line
//   open counts as one level). The blocks are
//   the parser's (OpensBlock), so a new block keyword is indented without a change here;
// - one space between tokens, none inside ( ) and [ ], before ',', around '.', between a name
//   and the '(' of its call, or after a unary '-' or '!';
// - comments stay where they are: a comment after code is two spaces after it, and the
//   comments of consecutive such lines start in one column; runs of blank lines become one;
//   no blank line at either end; lines end with '\n'.
// The result formats to itself. A file with syntax errors (or lexical ones) is not formatted:
// its errors are returned, as the parser reports them; an unknown property, a wrong number
// of values, an unknown type or a misplaced 'camera' do not prevent formatting.
struct FormatResult {
  bool ok = false;
  std::string text;
  std::vector<Diagnostic> diagnostics;  // the syntax errors when not ok (spans in `text`)
};
FormatResult FormatScene(std::string_view text, const Limits& limits = {});

}  // namespace lancer::lang
