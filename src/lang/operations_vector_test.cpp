#include <gtest/gtest.h>

#include <cmath>

#include "geometry/noise.h"
#include "lang/operations.h"

namespace lancer::lang {
namespace {

TEST(Random, UniformInZeroOneAndAFunctionOfTheSeed) {
  double sum = 0;
  int low = 0;
  constexpr int kCount = 20000;
  for (int i = 0; i < kCount; ++i) {
    const double r = RandomOf(Value::Int(i));
    ASSERT_GE(r, 0.0);
    ASSERT_LT(r, 1.0);
    EXPECT_EQ(r, RandomOf(Value::Int(i)));
    EXPECT_EQ(r, RandomOf(Value::Float(i)));
    sum += r;
    low += r < 0.25;
  }
  // Mean 1/2 and a quarter below 1/4, within about 5 standard deviations.
  EXPECT_NEAR(sum / kCount, 0.5, 0.011);
  EXPECT_NEAR(static_cast<double>(low) / kCount, 0.25, 0.016);
  EXPECT_NE(RandomOf(Value::Float(0.5)), RandomOf(Value::Float(0.25)));
}

// noise(x, y, z) is the patterns' noise (geometry/noise.h), at any point.
TEST(VectorOperations, NoiseIsThePatternsNoise) {
  for (const Vec3& p : {Vec3{0.5, 0.25, 0.75}, Vec3{-3.7, 12.01, 0.3}, Vec3{100.5, -0.001, 7}}) {
    const Value arguments[3] = {Value::Float(p.x), Value::Float(p.y), Value::Float(p.z)};
    Value r;
    ASSERT_FALSE(CallVectorBuiltin(kSymNoise, arguments, r));
    EXPECT_EQ(r.number, PerlinNoise(p));
  }
  const Value lattice[3] = {Value::Int(1), Value::Int(-2), Value::Int(3)};
  Value r;
  ASSERT_FALSE(CallVectorBuiltin(kSymNoise, lattice, r));
  EXPECT_EQ(r.number, 0.0);
}

TEST(VectorOperations, ArithmeticAndBuiltins) {
  const Value a = Value::Vector(1, 2, 3), b = Value::Vector(0, 0, 1);
  Value r;
  ASSERT_FALSE(ApplyBinary(Operator::kSubtract, a, b, r));
  EXPECT_EQ(r.vector[2], 2.0);
  ASSERT_FALSE(ApplyBinary(Operator::kMultiply, Value::Int(2), a, r));
  EXPECT_EQ(r.vector[1], 4.0);
  EXPECT_TRUE(ApplyBinary(Operator::kDivide, a, Value::Int(0), r));  // division by zero
  const Value pair[] = {a, b};
  ASSERT_FALSE(CallVectorBuiltin(kSymCross, pair, r));
  // (1,2,3) x (0,0,1) = (2*1 - 3*0, 3*0 - 1*1, 1*0 - 2*0)
  EXPECT_EQ(r.vector[0], 2.0);
  EXPECT_EQ(r.vector[1], -1.0);
  EXPECT_EQ(r.vector[2], 0.0);
  const Value zero[] = {Value::Vector(0, 0, 0)};
  EXPECT_TRUE(CallVectorBuiltin(kSymNormalize, zero, r));
  EXPECT_EQ(VectorBinaryType(Operator::kDivide, Type::kInt, Type::kVector), Type::kError);
  EXPECT_EQ(VectorBinaryType(Operator::kMultiply, Type::kInt, Type::kVector), Type::kVector);
}

}  // namespace
}  // namespace lancer::lang
