#include "render/deflate.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace lancer::render {
namespace {

// Inflates raw deflate data (no zlib header) with zlib; false when zlib finds it invalid or it
// does not end with a final block.
bool Inflate(const ByteBuffer& deflated, std::vector<std::uint8_t>* out) {
  z_stream stream{};
  if (inflateInit2(&stream, -15) != Z_OK) return false;
  out->assign(1 << 16, 0);
  std::size_t at = 0;
  stream.next_in = const_cast<Bytef*>(deflated.data());
  stream.avail_in = static_cast<uInt>(deflated.size());
  int status = Z_OK;
  while (status == Z_OK) {
    if (at == out->size()) out->resize(out->size() * 2);
    stream.next_out = out->data() + at;
    stream.avail_out = static_cast<uInt>(out->size() - at);
    const uInt room = stream.avail_out;
    status = inflate(&stream, Z_NO_FLUSH);
    at += room - stream.avail_out;
  }
  out->resize(at);
  const bool ended = status == Z_STREAM_END && stream.avail_in == 0;
  inflateEnd(&stream);
  return ended;
}

// Both passes over `data` cut into slices of `slice` bytes, appended to *out.
void Deflate(const std::vector<std::uint8_t>& data, std::size_t slice, bool final_block,
             ByteBuffer* out) {
  RunLengthDeflater deflater;
  for (std::size_t at = 0; at < data.size(); at += slice)
    deflater.Count(data.data() + at, std::min(slice, data.size() - at));
  deflater.Begin(final_block, out);
  for (std::size_t at = 0; at < data.size(); at += slice)
    deflater.Encode(data.data() + at, std::min(slice, data.size() - at));
  deflater.Finish();
}

std::vector<std::uint8_t> Noise(std::size_t size, std::uint32_t seed, int levels) {
  std::vector<std::uint8_t> data(size);
  for (auto& byte : data) {
    seed = seed * 1664525u + 1013904223u;
    byte = static_cast<std::uint8_t>((seed >> 24) % levels);
  }
  return data;
}

// Runs of every length from 1 to 600 (and across the 258 of one match), of changing values,
// between literals.
std::vector<std::uint8_t> Runs() {
  std::vector<std::uint8_t> data;
  for (int length = 1; length <= 600; ++length) {
    data.insert(data.end(), static_cast<std::size_t>(length),
                static_cast<std::uint8_t>(length * 7));
    data.push_back(static_cast<std::uint8_t>(length * 7 + 1));
  }
  return data;
}

// zlib inflates what the encoder writes back to the bytes given: noise of 2 to 256 levels (long
// and short codes), runs of every length, one byte, nothing at all, a single value; in one
// slice or many (a run then ends at a slice's end, in both passes alike).
TEST(RunLengthDeflate, ZlibInflatesItBackToTheBytes) {
  const std::vector<std::vector<std::uint8_t>> inputs = {Noise(100000, 1, 256),
                                                         Noise(100000, 2, 2),
                                                         Noise(5000, 3, 17),
                                                         Runs(),
                                                         {42},
                                                         {},
                                                         std::vector<std::uint8_t>(70000, 0),
                                                         Noise(300, 4, 3)};
  int cases = 0;
  for (const auto& data : inputs) {
    for (const std::size_t slice : {std::size_t{1} << 20, std::size_t{1000}, std::size_t{7}}) {
      SCOPED_TRACE(::testing::Message() << data.size() << " bytes, slices of " << slice);
      ByteBuffer deflated;
      std::vector<std::uint8_t> inflated;
      Deflate(data, slice, true, &deflated);
      ASSERT_TRUE(Inflate(deflated, &inflated));
      EXPECT_TRUE(inflated == data);
      ++cases;
    }
  }
  EXPECT_EQ(cases, 24);
}

// A block that is not final ends on a byte (an empty stored block after it), so that blocks
// made apart, joined, are one stream: what the PNG writer's bands rely on.
TEST(RunLengthDeflate, BlocksMadeApartJoinIntoOneStream) {
  const std::vector<std::uint8_t> first = Noise(20000, 5, 5), second = Runs(),
                                  third = Noise(999, 6, 256);
  ByteBuffer deflated;
  Deflate(first, 4096, false, &deflated);
  const std::size_t first_size = deflated.size();
  // The empty stored block: 3 header bits padded to the byte, then LEN 0, NLEN 0xffff.
  ASSERT_GE(first_size, 4u);
  EXPECT_EQ(std::vector<std::uint8_t>(deflated.end() - 4, deflated.end()),
            (std::vector<std::uint8_t>{0x00, 0x00, 0xff, 0xff}));
  Deflate(second, 4096, false, &deflated);
  Deflate(third, 4096, true, &deflated);
  std::vector<std::uint8_t> expected = first, inflated;
  expected.insert(expected.end(), second.begin(), second.end());
  expected.insert(expected.end(), third.begin(), third.end());
  ASSERT_TRUE(Inflate(deflated, &inflated));
  EXPECT_TRUE(inflated == expected);
  // The first block alone is no whole stream: it has no final block.
  ByteBuffer alone(deflated.begin(), deflated.begin() + first_size);
  EXPECT_FALSE(Inflate(alone, &inflated));
}

// zlib's own run-length strategy at level 1 (Z_RLE) on the same bytes: its size.
std::size_t ZlibRunLengthSize(const std::vector<std::uint8_t>& data) {
  z_stream stream{};
  EXPECT_EQ(deflateInit2(&stream, 1, Z_DEFLATED, -15, 8, Z_RLE), Z_OK);
  std::vector<std::uint8_t> out(deflateBound(&stream, data.size()));
  stream.next_in = const_cast<Bytef*>(data.data());
  stream.avail_in = static_cast<uInt>(data.size());
  stream.next_out = out.data();
  stream.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&stream, Z_FINISH), Z_STREAM_END);
  const std::size_t size = out.size() - stream.avail_out;
  deflateEnd(&stream);
  return size;
}

// As small as zlib's Z_RLE, which finds the same kind of matches (within 3 %, or a block
// header's 300 bytes): for runs, for noise of 2, 17 and 256 values; a long run costs a few
// bits per 258 bytes.
TEST(RunLengthDeflate, AsSmallAsZlibsRunLengthStrategy) {
  const std::vector<std::vector<std::uint8_t>> inputs = {Runs(), Noise(80000, 7, 2),
                                                         Noise(80000, 8, 17), Noise(80000, 9, 256),
                                                         std::vector<std::uint8_t>(1 << 20, 9)};
  for (const auto& data : inputs) {
    ByteBuffer deflated;
    Deflate(data, 1 << 16, true, &deflated);
    const std::size_t zlib = ZlibRunLengthSize(data);
    EXPECT_LT(deflated.size(), zlib * 103 / 100 + 300) << data.size() << " bytes";
  }
  ByteBuffer deflated;
  Deflate(std::vector<std::uint8_t>(1 << 20, 9), 1 << 16, true, &deflated);
  EXPECT_LT(deflated.size(), 2000u);
}

// Kraft's sum of 2^-length over the used symbols.
double KraftSum(const std::vector<std::uint8_t>& length) {
  double sum = 0;
  for (const std::uint8_t l : length)
    if (l > 0) sum += std::ldexp(1.0, -l);
  return sum;
}

// Code lengths: a full tree (Kraft's sum 1) whose lengths are -log2 of dyadic probabilities;
// never past the limit, even for Fibonacci frequencies (whose Huffman tree is a chain); one
// symbol gets one bit; unused symbols none.
TEST(HuffmanLengths, FullTreesWithinTheLimit) {
  std::vector<std::uint8_t> length(6);
  const std::uint32_t dyadic[6] = {32, 16, 8, 4, 2, 2};  // probabilities 1/2 .. 1/32, 1/32
  HuffmanLengths(dyadic, 6, 15, length.data());
  EXPECT_EQ(length, (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 5}));

  std::vector<std::uint32_t> fibonacci(40);
  fibonacci[0] = fibonacci[1] = 1;
  for (std::size_t i = 2; i < fibonacci.size(); ++i)
    fibonacci[i] = fibonacci[i - 1] + fibonacci[i - 2];
  for (const int limit : {15, 7}) {
    length.assign(fibonacci.size(), 0);
    HuffmanLengths(fibonacci.data(), static_cast<int>(fibonacci.size()), limit, length.data());
    EXPECT_LE(*std::max_element(length.begin(), length.end()), limit);
    EXPECT_DOUBLE_EQ(KraftSum(length), 1.0);
    // The more frequent symbol never has the longer code.
    for (std::size_t i = 1; i < length.size(); ++i) EXPECT_LE(length[i], length[i - 1]);
  }

  const std::uint32_t one[4] = {0, 0, 5, 0};
  length.assign(4, 9);
  HuffmanLengths(one, 4, 15, length.data());
  EXPECT_EQ(length, (std::vector<std::uint8_t>{0, 0, 1, 0}));
}

}  // namespace
}  // namespace lancer::render
