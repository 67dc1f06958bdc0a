// Arithmetic compiled into programs (lang/number_program.h): the values and the errors of the
// tree walk, step for step.
#include "lang/number_program.h"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <limits>
#include <string>

#include "lang/interner.h"
#include "lang/load_scene.h"

namespace lancer::lang {
namespace {

LoadResult Load(const std::string& text, bool programs) {
  LoadOptions options;
  options.number_programs = programs;
  return LoadScene(SourceFile("test.scn", text), {}, options);
}

// Every operation a program has, in a loop and a procedure ('flottant' parameters given a
// 'flottant' and an 'entier'), against the tree walk's answers bit for bit, and against a few
// computed here.
TEST(NumberProgram, LoopArithmeticIsTheTreeWalks) {
  const std::string text =
      "camera angle 0.8 end\n"
      "proc row(flottant y, entier k)\n"
      "  for i = 0 to 40\n"
      "    put sphere center (i - floor(i / 7) * 7) * 0.25 - y / 3,\n"
      "        -(k * i - 5) * 0.1 + round(y * 1.5) - ceil(i / 4.0),\n"
      "        10 + floor(-y) * 0.5 + (i * i * i) / 1000.0 + floor(i)\n"
      "      radius 0.1 + (i - 20) * (i - 20) / 4000\n"
      "      color 10 + i * 5, 255 - i * 6, (k * 37 + i * 11) - floor((k * 37 + i * 11) / 256) * "
      "256\n"
      "    end\n"
      "  end\n"
      "end\n"
      "row(0.5, 2)\n"
      "row(3, -1)\n"
      "row(-2.25, 7)\n";
  const LoadResult compiled = Load(text, true);
  const LoadResult walked = Load(text, false);
  ASSERT_TRUE(compiled.scene);
  ASSERT_TRUE(walked.scene);
  const auto& spheres = compiled.scene->spheres;
  ASSERT_EQ(spheres.size(), 3u * 41);
  ASSERT_EQ(walked.scene->spheres.size(), spheres.size());
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    EXPECT_EQ(spheres[s].center, walked.scene->spheres[s].center) << s;
    EXPECT_EQ(spheres[s].radius, walked.scene->spheres[s].radius) << s;
    EXPECT_EQ(compiled.scene->materials[spheres[s].material].color,
              walked.scene->materials[walked.scene->spheres[s].material].color)
        << s;
  }
  // row(0.5, 2), i = 9: floor(9 / 7) = 1, round(0.75) = 1, ceil(2.25) = 3, floor(-0.5) = -1.
  const shapes::Sphere& nine = spheres[9];
  EXPECT_EQ(nine.center.x, 2 * 0.25 - 0.5 / 3);
  EXPECT_EQ(nine.center.y, -(2 * 9 - 5) * 0.1 + 1 - 3);
  EXPECT_EQ(nine.center.z, 10 + -1 * 0.5 + 729 / 1000.0 + 9);
  EXPECT_EQ(nine.radius, 0.1 + 121 / 4000.0);
  const Vec3 colour = compiled.scene->materials[nine.material].color;
  EXPECT_EQ(colour.x, 55 / 255.0);
  EXPECT_EQ(colour.z, (2 * 37 + 99) / 255.0);
  // row(3, -1), i = 40: the 'entier' 3 in a 'flottant': round(4.5) = 5, floor(-3) = -3.
  const shapes::Sphere& last = spheres[2 * 41 - 1];
  EXPECT_EQ(last.center.y, -(-40 - 5) * 0.1 + 5 - 10);
  EXPECT_EQ(last.center.z, 10 + -3 * 0.5 + 64000 / 1000.0 + 40);
}

// Each form of each operation (its right operand a constant, a local, or an operation), in a
// loop of a procedure, against the same arithmetic done here.
TEST(NumberProgram, EveryFormOfEveryOperation) {
  struct Case {
    const char* text;
    double (*expected)(std::int64_t i, double y, std::int64_t k);
  };
  const Case cases[] = {
      {"y * 1.5 + 0.5 - 0.125",
       [](std::int64_t, double y, std::int64_t) { return y * 1.5 + 0.5 - 0.125; }},
      {"i / 4.0 + y", [](std::int64_t i, double y, std::int64_t) { return i / 4.0 + y; }},
      {"i * 0.5 - y", [](std::int64_t i, double y, std::int64_t) { return i * 0.5 - y; }},
      {"i * 0.5 * y", [](std::int64_t i, double y, std::int64_t) { return i * 0.5 * y; }},
      {"i * 0.5 / y", [](std::int64_t i, double y, std::int64_t) { return i * 0.5 / y; }},
      {"(i * 7 - 5 + 3) * 1.0",
       [](std::int64_t i, double, std::int64_t) { return (i * 7 - 5 + 3) * 1.0; }},
      {"(i * k - k + k) * 1.0",
       [](std::int64_t i, double, std::int64_t k) { return (i * k - k + k) * 1.0; }},
      {"(i * 0.5) + (y * 2)",
       [](std::int64_t i, double y, std::int64_t) { return i * 0.5 + y * 2; }},
      {"(i * 0.5) - (y * 2)",
       [](std::int64_t i, double y, std::int64_t) { return i * 0.5 - y * 2; }},
      {"(i * 0.5) * (y - 2)",
       [](std::int64_t i, double y, std::int64_t) { return i * 0.5 * (y - 2); }},
      {"(i * 0.5) / (y + 9)",
       [](std::int64_t i, double y, std::int64_t) { return i * 0.5 / (y + 9); }},
      {"((i + 1) * (k - 1) - (i - k) + (k + i)) * 1.0",
       [](std::int64_t i, double, std::int64_t k) {
         return static_cast<double>((i + 1) * (k - 1) - (i - k) + (k + i));
       }},
      {"-(i * k) * 1.0 - -y",
       [](std::int64_t i, double y, std::int64_t k) { return -(i * k) * 1.0 - -y; }},
      {"floor(i / 4.0 - y) + ceil(y * i) + round(i * 0.5 + y) + floor(i) * 1.0",
       [](std::int64_t i, double y, std::int64_t) {
         return static_cast<double>(static_cast<std::int64_t>(std::floor(i / 4.0 - y)) +
                                    static_cast<std::int64_t>(std::ceil(y * i)) +
                                    static_cast<std::int64_t>(std::round(i * 0.5 + y)) + i);
       }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string text = std::string(
                                 "proc p(flottant y, entier k)\n  for i = 0 to 5\n    put "
                                 "sphere center ") +
                             c.text + ", 0, 9 radius 1 end\n  end\nend\np(0.75, 3)\np(2, -4)\n";
    const LoadResult result = Load(text, true);
    ASSERT_TRUE(result.scene) << (result.diagnostics.empty() ? "" : result.diagnostics[0].message);
    ASSERT_EQ(result.scene->spheres.size(), 12u);
    for (int call = 0; call < 2; ++call) {
      for (std::int64_t i = 0; i <= 5; ++i) {
        const double y = call == 0 ? 0.75 : 2;
        const std::int64_t k = call == 0 ? 3 : -4;
        EXPECT_EQ(result.scene->spheres[call * 6 + i].center.x, c.expected(i, y, k))
            << "i " << i << ", y " << y << ", k " << k;
      }
    }
  }
}

// What fails at run time fails with the tree walk's error, where the tree walk reports it.
TEST(NumberProgram, RunTimeErrorsAreTheTreeWalks) {
  const char* bodies[] = {
      "put sphere center 0, 0, 1 / (i - 2) radius 1 end",  // division by zero
      "put sphere center 0, 0, n * 4611686018427387904 + i * 4611686018427387904 radius 1 end",
      "put sphere center 0, 0, floor(i * 1e300) * 1.0 radius 1 end",  // rounds past 64 bits
      "put sphere center 0, 0, (i + 1) * 1e308 * 10.0 radius 1 end",  // not finite
      "put sphere center 0, 0, -(n - 9223372036854775807 - i) * 1.0 radius 1 end",  // -(min)
  };
  const DiagnosticKind kinds[] = {DiagnosticKind::DivisionByZero, DiagnosticKind::IntegerOverflow,
                                  DiagnosticKind::IntegerOverflow, DiagnosticKind::NotFinite,
                                  DiagnosticKind::IntegerOverflow};
  for (int b = 0; b < 5; ++b) {
    SCOPED_TRACE(bodies[b]);
    const std::string text = std::string("proc f(entier n)\n  for i = 0 to 3\n    ") + bodies[b] +
                             "\n  end\nend\nf(1)\n";
    const LoadResult compiled = Load(text, true);
    const LoadResult walked = Load(text, false);
    EXPECT_FALSE(compiled.scene);
    ASSERT_EQ(compiled.diagnostics.size(), walked.diagnostics.size());
    ASSERT_GE(compiled.diagnostics.size(), 1u);
    EXPECT_EQ(compiled.diagnostics[0].kind, kinds[b]) << compiled.diagnostics[0].message;
    for (std::size_t d = 0; d < compiled.diagnostics.size(); ++d) {
      EXPECT_EQ(compiled.diagnostics[d].kind, walked.diagnostics[d].kind);
      EXPECT_EQ(compiled.diagnostics[d].span.begin, walked.diagnostics[d].span.begin);
      EXPECT_EQ(compiled.diagnostics[d].span.end, walked.diagnostics[d].span.end);
      EXPECT_EQ(compiled.diagnostics[d].message, walked.diagnostics[d].message);
    }
  }
}

// The programs themselves, on nodes made here: what compiles, the steps it makes, what a run
// answers, and where a run says it failed.
struct Nodes {
  IntegerExpr Int(std::int64_t v) {
    IntegerExpr e;
    e.kind = ExprKind::kInteger;
    e.type = Type::kInt;
    e.value = v;
    e.constant = &constants.emplace_back(Value::Int(v));
    return e;
  }
  NameExpr Local(std::uint32_t slot, Type type) {
    NameExpr e;
    e.kind = ExprKind::kName;
    e.type = type;
    e.slot = {Slot::Scope::kLocal, slot};
    return e;
  }
  BinaryExpr Binary(Operator op, Expr& left, Expr& right, Type type) {
    BinaryExpr e;
    e.kind = ExprKind::kBinary;
    e.type = type;
    e.op = op;
    e.left = &left;
    e.right = &right;
    return e;
  }
  std::deque<Value> constants;
};

TEST(NumberProgram, CompilesArithmeticAndRunsIt) {
  Nodes nodes;
  Arena arena;
  // (a * 3 - b) / a, a an 'entier' local, b a 'flottant' one.
  NameExpr a = nodes.Local(0, Type::kInt), b = nodes.Local(1, Type::kFloat);
  IntegerExpr three = nodes.Int(3);
  BinaryExpr times = nodes.Binary(Operator::kMultiply, a, three, Type::kInt);
  BinaryExpr minus = nodes.Binary(Operator::kSubtract, times, b, Type::kFloat);
  BinaryExpr over = nodes.Binary(Operator::kDivide, minus, a, Type::kFloat);
  const NumberProgram* program = CompileNumber(over, arena);
  ASSERT_NE(program, nullptr);
  // a; * 3; as a 'flottant'; - b; / a: the constant and the locals on the right in the steps.
  ASSERT_EQ(program->size, 5u);
  EXPECT_EQ(program->steps[0].op, NumberOp::kLocalInt);
  EXPECT_EQ(program->steps[1].op, NumberOp::kMultiplyIntValue);
  EXPECT_EQ(program->steps[2].op, NumberOp::kToFloat);
  EXPECT_EQ(program->steps[3].op, NumberOp::kSubtractFloatLocal);
  EXPECT_EQ(program->steps[4].op, NumberOp::kDivideFloatLocal);
  Value frame[2] = {Value::Int(4), Value::Float(0.5)};
  Number answer;
  ASSERT_TRUE(RunNumber(*program, frame, &answer));
  EXPECT_EQ(answer.number, (4 * 3 - 0.5) / 4);
  // A 'flottant' local holding an 'entier' reads as its 'flottant'.
  frame[1] = Value::Int(2);
  ASSERT_TRUE(RunNumber(*program, frame, &answer));
  EXPECT_EQ(answer.number, 10.0 / 4);
  // a = 0: the division fails.
  frame[0] = Value::Int(0);
  EXPECT_FALSE(RunNumber(*program, frame, &answer));
  // An 'entier' overflow fails.
  frame[0] = Value::Int(std::numeric_limits<std::int64_t>::max() / 2);
  EXPECT_FALSE(RunNumber(*program, frame, &answer));

  // A right operand that is itself an operation goes through the stack.
  BinaryExpr sum = nodes.Binary(Operator::kAdd, b, times, Type::kFloat);
  program = CompileNumber(sum, arena);
  ASSERT_NE(program, nullptr);
  frame[0] = Value::Int(5);
  frame[1] = Value::Float(0.25);
  ASSERT_TRUE(RunNumber(*program, frame, &answer));
  EXPECT_EQ(answer.number, 0.25 + 15);

  // One operation alone is walked: no program.
  EXPECT_EQ(CompileNumber(times, arena), nullptr);
  // A comparison is not arithmetic: no program.
  BinaryExpr less = nodes.Binary(Operator::kLess, a, three, Type::kBool);
  EXPECT_EQ(CompileNumber(less, arena), nullptr);
  // A sum that nests deeper than the stack: no program.
  std::deque<BinaryExpr> chain;
  Expr* right = &a;
  for (int level = 0; level < NumberProgram::kMaxDepth + 2; ++level) {
    BinaryExpr inner = nodes.Binary(Operator::kAdd, a, *right, Type::kInt);
    // a + (a + (a + ...)): each level's left operand waits on the stack.
    right = &chain.emplace_back(inner);
  }
  EXPECT_EQ(CompileNumber(*right, arena), nullptr);
}

}  // namespace
}  // namespace lancer::lang
