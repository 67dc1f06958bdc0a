// Every built-in function and operator of the language, evaluated both ways a scene can
// evaluate it: folded by the checker (constant arguments) and computed by the interpreter
// (the same arguments passed to a procedure's parameters). The expected values are worked out
// by hand from the definitions (sin(pi / 6) = 1/2, atan2(y, x) is the angle of the point
// (x, y), round takes halves away from zero, …), never taken from Lancer's output.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lang/load_scene.h"

namespace lancer::lang {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Evaluated {
  bool ok = false;  // no error
  std::vector<DiagnosticKind> kinds;
  double value = 0;         // the number, when ok
  bool is_integer = false;  // the value is an 'entier' (accepted by an 'entier' parameter)
};

struct Both {
  Evaluated folded, computed;
};

std::vector<DiagnosticKind> Kinds(const LoadResult& result) {
  std::vector<DiagnosticKind> kinds;
  for (const Diagnostic& d : result.diagnostics) kinds.push_back(d.kind);
  return kinds;
}

LoadResult Load(const std::string& text) { return LoadScene(SourceFile("t.scn", text), {}); }

// No error (these scenes exist to compute a value: warnings about what they draw, such as
// 'no light', do not concern them).
bool NoErrors(const LoadResult& result) {
  for (const Diagnostic& d : result.diagnostics) {
    if (d.severity == Severity::Error) return false;
  }
  return true;
}

bool IsIntegerLiteral(const std::string& text) {
  if (text.empty()) return false;
  for (std::size_t i = text[0] == '-' ? 1 : 0; i < text.size(); ++i) {
    if (text[i] < '0' || text[i] > '9') return false;
  }
  return true;
}

std::string TypeOf(const std::string& argument) {
  if (argument == "true" || argument == "false") return "booleen";
  return IsIntegerLiteral(argument) ? "entier" : "flottant";
}

// `pattern` with $0, $1, … replaced by the arguments (as literals in parentheses) or by the
// names of parameters a0, a1, …
std::string Substitute(const std::string& pattern, const std::vector<std::string>& arguments,
                       bool as_parameters) {
  std::string out;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] == '$' && i + 1 < pattern.size()) {
      const std::size_t k = static_cast<std::size_t>(pattern[++i] - '0');
      out += as_parameters ? "a" + std::to_string(k) : "(" + arguments.at(k) + ")";
    } else {
      out += pattern[i];
    }
  }
  return out;
}

// A scene that places `use` (with VALUE standing for the expression) at the top level or,
// computed from parameters, inside a procedure called with the arguments.
std::string Scene(const std::string& pattern, const std::vector<std::string>& arguments,
                  bool at_run_time, const std::string& use) {
  const std::string expression = Substitute(pattern, arguments, at_run_time);
  std::string statement = use;
  statement.replace(statement.find("VALUE"), 5, expression);
  std::string text = "proc whole(entier n) end\n";
  if (!at_run_time) return text + statement + "\n";
  std::string parameters, values;
  for (std::size_t k = 0; k < arguments.size(); ++k) {
    parameters += (k ? ", " : "") + TypeOf(arguments[k]) + " a" + std::to_string(k);
    values += (k ? ", " : "") + arguments[k];
  }
  return text + "proc run(" + parameters + ")\n  " + statement + "\nend\nrun(" + values + ")\n";
}

Evaluated EvaluateOne(const std::string& pattern, const std::vector<std::string>& arguments,
                      bool at_run_time) {
  Evaluated out;
  const LoadResult number =
      Load(Scene(pattern, arguments, at_run_time, "put sphere center VALUE, 0, 0 radius 1 end"));
  out.kinds = Kinds(number);
  out.ok = number.scene.has_value() && NoErrors(number);
  if (!out.ok) return out;
  out.value = number.scene->spheres.at(0).center.x;
  out.is_integer = Load(Scene(pattern, arguments, at_run_time, "whole(VALUE)")).scene.has_value();
  return out;
}

Both Evaluate(const std::string& pattern, const std::vector<std::string>& arguments = {}) {
  return {EvaluateOne(pattern, arguments, false), EvaluateOne(pattern, arguments, true)};
}

// Whether a booleen expression holds, folded and computed.
std::pair<bool, bool> Holds(const std::string& pattern, const std::vector<std::string>& arguments) {
  const auto one = [&](bool at_run_time) {
    const LoadResult result =
        Load(Scene(pattern, arguments, at_run_time, "if VALUE then put light intensity 1 end end"));
    EXPECT_TRUE(NoErrors(result)) << pattern;
    return result.scene && result.scene->lights.size() == 1;
  };
  return {one(false), one(true)};
}

// Both ways give `expected` exactly, as an 'entier' or a 'flottant'.
void ExpectExactly(const std::string& pattern, const std::vector<std::string>& arguments,
                   double expected, bool integer) {
  const Both both = Evaluate(pattern, arguments);
  for (const Evaluated* way : {&both.folded, &both.computed}) {
    const Evaluated& e = *way;
    SCOPED_TRACE(way == &both.folded ? "folded by the checker" : "computed at run time");
    ASSERT_TRUE(e.ok) << Substitute(pattern, arguments, false);
    EXPECT_EQ(e.value, expected) << Substitute(pattern, arguments, false);
    EXPECT_EQ(e.is_integer, integer) << Substitute(pattern, arguments, false);
  }
}

void ExpectFloat(const std::string& pattern, const std::vector<std::string>& arguments,
                 double expected) {
  ExpectExactly(pattern, arguments, expected, false);
}

void ExpectInteger(const std::string& pattern, const std::vector<std::string>& arguments,
                   double expected) {
  ExpectExactly(pattern, arguments, expected, true);
}

// Within a few units in the last place of `expected` (the libm may round differently).
void ExpectNear(const std::string& pattern, const std::vector<std::string>& arguments,
                double expected) {
  const Both both = Evaluate(pattern, arguments);
  for (const Evaluated* way : {&both.folded, &both.computed}) {
    const Evaluated& e = *way;
    SCOPED_TRACE(way == &both.folded ? "folded by the checker" : "computed at run time");
    ASSERT_TRUE(e.ok) << Substitute(pattern, arguments, false);
    EXPECT_NEAR(e.value, expected, 4e-16 * std::max(1.0, std::fabs(expected)))
        << Substitute(pattern, arguments, false);
    EXPECT_FALSE(e.is_integer) << Substitute(pattern, arguments, false);
  }
}

void ExpectError(const std::string& pattern, const std::vector<std::string>& arguments,
                 DiagnosticKind kind) {
  const Both both = Evaluate(pattern, arguments);
  EXPECT_EQ(both.folded.kinds, std::vector<DiagnosticKind>{kind})
      << Substitute(pattern, arguments, false);
  EXPECT_EQ(both.computed.kinds, std::vector<DiagnosticKind>{kind})
      << Substitute(pattern, arguments, false);
}

TEST(Builtins, SinCosTanTakeRadians) {
  ExpectFloat("sin($0)", {"0"}, 0);
  ExpectNear("sin($0)", {"pi / 6"}, 0.5);
  ExpectFloat("sin($0)", {"pi / 2"}, 1);
  ExpectFloat("sin($0)", {"-pi / 2"}, -1);
  ExpectFloat("cos($0)", {"0"}, 1);
  ExpectNear("cos($0)", {"pi / 3"}, 0.5);
  ExpectFloat("cos($0)", {"pi"}, -1);
  ExpectFloat("tan($0)", {"0"}, 0);
  ExpectNear("tan($0)", {"pi / 4"}, 1);
  ExpectNear("tan($0)", {"-pi / 4"}, -1);
}

TEST(Builtins, InverseTrigonometryGivesRadians) {
  ExpectNear("asin($0)", {"1"}, kPi / 2);
  ExpectNear("asin($0)", {"0.5"}, kPi / 6);
  ExpectNear("asin($0)", {"-1"}, -kPi / 2);
  ExpectFloat("acos($0)", {"1"}, 0);
  ExpectNear("acos($0)", {"0"}, kPi / 2);
  ExpectNear("acos($0)", {"0.5"}, kPi / 3);
  ExpectNear("acos($0)", {"-1"}, kPi);
  ExpectFloat("atan($0)", {"0"}, 0);
  ExpectNear("atan($0)", {"1"}, kPi / 4);
  ExpectNear("atan($0)", {"-1"}, -kPi / 4);
  ExpectError("asin($0)", {"1.5"}, DiagnosticKind::NotFinite);
  ExpectError("acos($0)", {"-2"}, DiagnosticKind::NotFinite);
}

// atan2(y, x) is the angle of the point (x, y): y first, as in C.
TEST(Builtins, Atan2TakesYThenX) {
  ExpectNear("atan2($0, $1)", {"1", "0"}, kPi / 2);
  ExpectFloat("atan2($0, $1)", {"0", "1"}, 0);
  ExpectNear("atan2($0, $1)", {"0", "-1"}, kPi);
  ExpectNear("atan2($0, $1)", {"-1", "0"}, -kPi / 2);
  ExpectNear("atan2($0, $1)", {"1", "1"}, kPi / 4);
  ExpectNear("atan2($0, $1)", {"-1", "-1"}, -3 * kPi / 4);
  // tan of the angle of (2, 1) is 1/2; atan(1/2) = 0.463647609000806116214…
  ExpectNear("atan2($0, $1)", {"1", "2"}, 0.4636476090008061162);
  ExpectNear("atan2($0, $1)", {"2.5", "2.5"}, kPi / 4);
}

TEST(Builtins, SqrtExpLogPow) {
  ExpectFloat("sqrt($0)", {"16"}, 4);
  ExpectFloat("sqrt($0)", {"0.25"}, 0.5);
  ExpectFloat("sqrt($0)", {"0"}, 0);
  ExpectNear("sqrt($0)", {"2"}, 1.4142135623730950488);
  ExpectError("sqrt($0)", {"-1"}, DiagnosticKind::NotFinite);
  ExpectFloat("exp($0)", {"0"}, 1);
  ExpectNear("exp($0)", {"1"}, 2.7182818284590452354);
  ExpectNear("exp($0)", {"-1"}, 0.36787944117144232160);
  ExpectError("exp($0)", {"1000"}, DiagnosticKind::NotFinite);
  // log is the natural logarithm, not log10.
  ExpectFloat("log($0)", {"1"}, 0);
  ExpectNear("log($0)", {"10"}, 2.3025850929940456840);
  ExpectNear("log($0)", {"2.7182818284590452354"}, 1);
  ExpectError("log($0)", {"0"}, DiagnosticKind::NotFinite);
  ExpectError("log($0)", {"-1"}, DiagnosticKind::NotFinite);
  // pow(x, y) is x to the power y: x first.
  ExpectFloat("pow($0, $1)", {"2", "10"}, 1024);
  ExpectFloat("pow($0, $1)", {"10", "2"}, 100);
  ExpectFloat("pow($0, $1)", {"2", "-1"}, 0.5);
  ExpectFloat("pow($0, $1)", {"9", "0.5"}, 3);
  ExpectError("pow($0, $1)", {"10", "400"}, DiagnosticKind::NotFinite);
}

TEST(Builtins, AbsMinMaxKeepEntiers) {
  ExpectInteger("abs($0)", {"-3"}, 3);
  ExpectInteger("abs($0)", {"4"}, 4);
  ExpectFloat("abs($0)", {"-2.5"}, 2.5);
  ExpectError("abs($0 - 1)", {"-9223372036854775807"}, DiagnosticKind::IntegerOverflow);
  ExpectInteger("min($0, $1)", {"1", "2"}, 1);
  ExpectInteger("min($0, $1)", {"-3", "-4"}, -4);
  ExpectFloat("min($0, $1)", {"2.5", "1"}, 1);
  ExpectInteger("max($0, $1)", {"1", "2"}, 2);
  ExpectInteger("max($0, $1)", {"-3", "-4"}, -3);
  ExpectFloat("max($0, $1)", {"1.5", "2"}, 2);
  ExpectFloat("max($0, $1)", {"2.5", "-7"}, 2.5);
}

TEST(Builtins, FloorCeilGiveEntiers) {
  ExpectInteger("floor($0)", {"2.7"}, 2);
  ExpectInteger("floor($0)", {"-2.5"}, -3);
  ExpectInteger("floor($0)", {"5"}, 5);
  ExpectInteger("ceil($0)", {"2.1"}, 3);
  ExpectInteger("ceil($0)", {"-2.5"}, -2);
  ExpectInteger("ceil($0)", {"-7"}, -7);
  ExpectError("floor($0)", {"1e19"}, DiagnosticKind::IntegerOverflow);
}

// Halves away from zero (not to even, not floor(x + 0.5)).
TEST(Builtins, RoundTakesHalvesAwayFromZero) {
  ExpectInteger("round($0)", {"2.5"}, 3);
  ExpectInteger("round($0)", {"-2.5"}, -3);
  ExpectInteger("round($0)", {"0.5"}, 1);
  ExpectInteger("round($0)", {"-0.5"}, -1);
  ExpectInteger("round($0)", {"1.5"}, 2);
  ExpectInteger("round($0)", {"2.4"}, 2);
  ExpectInteger("round($0)", {"-2.6"}, -3);
  // The largest double below 1/2: floor(x + 0.5) would give 1.
  ExpectInteger("round($0)", {"0.49999999999999994"}, 0);
  ExpectInteger("round($0)", {"7"}, 7);
}

TEST(Builtins, PiIsTheConstant) {
  ExpectFloat("pi", {}, kPi);
  ExpectFloat("$0 * pi", {"2"}, 2 * kPi);
}

TEST(Builtins, WrongArgumentsAreErrors) {
  EXPECT_EQ(Kinds(Load("let x = atan2(1)")),
            std::vector<DiagnosticKind>{DiagnosticKind::WrongArgumentCount});
  EXPECT_EQ(Kinds(Load("let x = sin(1, 2)")),
            std::vector<DiagnosticKind>{DiagnosticKind::WrongArgumentCount});
  EXPECT_EQ(Kinds(Load("let x = sqrt(true)")),
            std::vector<DiagnosticKind>{DiagnosticKind::ArgumentType});
}

TEST(Operators, DivisionAlwaysGivesAFlottant) {
  ExpectFloat("$0 / $1", {"7", "2"}, 3.5);
  ExpectFloat("$0 / $1", {"-7", "2"}, -3.5);
  ExpectFloat("$0 / $1", {"6", "2"}, 3);  // a flottant even when it divides exactly
  ExpectNear("$0 / $1", {"1", "3"}, 0.33333333333333333333);
  ExpectFloat("$0 / $1", {"1.5", "0.5"}, 3);
  ExpectError("$0 / $1", {"1", "0"}, DiagnosticKind::DivisionByZero);
  ExpectError("$0 / $1", {"1.5", "0.0"}, DiagnosticKind::DivisionByZero);
  ExpectError("$0 / $1", {"1e300", "1e-300"}, DiagnosticKind::NotFinite);
}

TEST(Operators, ArithmeticKeepsEntiersAndMixesToFlottant) {
  ExpectInteger("$0 + $1", {"2", "3"}, 5);
  ExpectFloat("$0 + $1", {"2", "0.5"}, 2.5);
  ExpectInteger("$0 - $1", {"2", "5"}, -3);
  ExpectFloat("$0 - $1", {"2.5", "5"}, -2.5);
  ExpectInteger("$0 * $1", {"3", "4"}, 12);
  ExpectFloat("$0 * $1", {"1.5", "2"}, 3);
  ExpectInteger("-$0", {"3"}, -3);
  ExpectInteger("-$0", {"-3"}, 3);
  ExpectFloat("-$0", {"2.5"}, -2.5);
  // Entier arithmetic is exact past 2^53, where doubles are not: both operands would be
  // 2^53 as doubles.
  ExpectInteger("$0 - $1", {"9007199254740993", "9007199254740992"}, 1);
  ExpectError("$0 + $1", {"9223372036854775807", "1"}, DiagnosticKind::IntegerOverflow);
  ExpectError("$0 * $1", {"4611686018427387904", "2"}, DiagnosticKind::IntegerOverflow);
  ExpectError("-($0 - 1)", {"-9223372036854775807"}, DiagnosticKind::IntegerOverflow);
  ExpectError("$0 * $1", {"1e200", "1e200"}, DiagnosticKind::NotFinite);
}

TEST(Operators, PrecedenceAndAssociativity) {
  ExpectInteger("$0 + $1 * $2", {"2", "3", "4"}, 14);
  ExpectInteger("($0 + $1) * $2", {"2", "3", "4"}, 20);
  ExpectInteger("$0 - $1 - $2", {"10", "2", "3"}, 5);
  ExpectFloat("$0 / $1 / $2", {"8", "4", "2"}, 1);
  ExpectFloat("$0 * $1 / $2", {"2", "3", "4"}, 1.5);
  ExpectInteger("-$0 * $1", {"2", "3"}, -6);
  ExpectInteger("$0 - -$1", {"2", "2"}, 4);
}

TEST(Operators, ComparisonsAndLogic) {
  using Pair = std::pair<bool, bool>;
  EXPECT_EQ(Holds("$0 < $1", {"1", "2"}), Pair(true, true));
  EXPECT_EQ(Holds("$0 < $1", {"2", "1"}), Pair(false, false));
  EXPECT_EQ(Holds("$0 < $1", {"2", "2"}), Pair(false, false));
  EXPECT_EQ(Holds("$0 <= $1", {"2", "2"}), Pair(true, true));
  EXPECT_EQ(Holds("$0 <= $1", {"2.5", "2"}), Pair(false, false));
  EXPECT_EQ(Holds("$0 > $1", {"3", "2"}), Pair(true, true));
  EXPECT_EQ(Holds("$0 > $1", {"2", "2"}), Pair(false, false));
  EXPECT_EQ(Holds("$0 >= $1", {"2", "2.0"}), Pair(true, true));
  EXPECT_EQ(Holds("$0 >= $1", {"1", "2"}), Pair(false, false));
  EXPECT_EQ(Holds("$0 == $1", {"2", "2.0"}), Pair(true, true));
  EXPECT_EQ(Holds("$0 == $1", {"9007199254740993", "9007199254740992"}), Pair(false, false));
  EXPECT_EQ(Holds("$0 != $1", {"1", "1"}), Pair(false, false));
  EXPECT_EQ(Holds("$0 != $1", {"1", "1.5"}), Pair(true, true));
  EXPECT_EQ(Holds("$0 == $1", {"true", "false"}), Pair(false, false));
  EXPECT_EQ(Holds("$0 != $1", {"true", "false"}), Pair(true, true));
  EXPECT_EQ(Holds("$0 and $1", {"true", "false"}), Pair(false, false));
  EXPECT_EQ(Holds("$0 && $1", {"true", "true"}), Pair(true, true));
  EXPECT_EQ(Holds("$0 or $1", {"false", "true"}), Pair(true, true));
  EXPECT_EQ(Holds("$0 || $1", {"false", "false"}), Pair(false, false));
  EXPECT_EQ(Holds("not $0", {"true"}), Pair(false, false));
  EXPECT_EQ(Holds("!$0", {"false"}), Pair(true, true));
  // 'and' binds tighter than 'or'; 'not' tighter than both.
  EXPECT_EQ(Holds("$0 or $1 and $0", {"true", "false"}), Pair(true, true));
  EXPECT_EQ(Holds("not $0 or $1", {"true", "true"}), Pair(true, true));
}

TEST(Operators, AndOrEvaluateTheirRightOperandOnlyWhenItDecides) {
  // With n = 0 the right operand would divide by zero.
  EXPECT_TRUE(
      NoErrors(Load("proc p(entier n) if n != 0 and 1 / n > 0 then put light intensity 1 "
                    "end end end p(0)")));
  EXPECT_TRUE(
      NoErrors(Load("proc p(entier n) if n == 0 or 1 / n > 0 then put light intensity 1 "
                    "end end end p(0)")));
}

}  // namespace
}  // namespace lancer::lang
