#include "render/png_writer.h"

#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

namespace lancer::render {
namespace {

Image Pixels(int width, int height, std::uint32_t seed, bool noisy) {
  Image image{width, height, UninitialisedVector<std::uint8_t>(std::size_t(width) * height * 3, 0)};
  std::uint32_t state = seed;
  for (std::size_t k = 0; k < image.rgb.size(); ++k) {
    state = state * 1664525u + 1013904223u;  // a linear congruential generator
    image.rgb[k] = noisy ? static_cast<std::uint8_t>(state >> 24)
                         : static_cast<std::uint8_t>(k / 3 / width * 7 + (k % 3) * 50);
  }
  return image;
}

std::uint32_t Uint32At(const std::string& s, std::size_t at) {
  return std::uint32_t(std::uint8_t(s[at])) << 24 | std::uint32_t(std::uint8_t(s[at + 1])) << 16 |
         std::uint32_t(std::uint8_t(s[at + 2])) << 8 | std::uint32_t(std::uint8_t(s[at + 3]));
}

struct Chunk {
  std::string type, data;
  std::uint32_t crc;
};

// The chunks after the signature, as the PNG specification lays them out.
std::vector<Chunk> Chunks(const std::string& png) {
  std::vector<Chunk> chunks;
  std::size_t at = 8;
  while (at + 12 <= png.size()) {
    const std::uint32_t length = Uint32At(png, at);
    chunks.push_back(
        {png.substr(at + 4, 4), png.substr(at + 8, length), Uint32At(png, at + 8 + length)});
    at += 12 + length;
  }
  EXPECT_EQ(at, png.size());
  return chunks;
}

// The rows as the 'up' filter makes them, written here from the PNG specification: a filter
// byte 2, then each byte minus the byte above it (zero above the first row).
std::string UpFiltered(const Image& image) {
  const std::size_t row = std::size_t(image.width) * 3;
  std::string out;
  for (int j = 0; j < image.height; ++j) {
    out += '\x02';
    for (std::size_t i = 0; i < row; ++i) {
      const std::uint8_t above = j == 0 ? 0 : image.rgb[(j - 1) * row + i];
      out += static_cast<char>(static_cast<std::uint8_t>(image.rgb[j * row + i] - above));
    }
  }
  return out;
}

// Decodes with libpng, from memory.
UninitialisedVector<std::uint8_t> DecodeWithLibpng(const std::string& png, int* width,
                                                   int* height) {
  png_image decoder{};
  decoder.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&decoder, png.data(), png.size())) return {};
  decoder.format = PNG_FORMAT_RGB;
  UninitialisedVector<std::uint8_t> rgb(PNG_IMAGE_SIZE(decoder));
  if (!png_image_finish_read(&decoder, nullptr, rgb.data(), 0, nullptr)) return {};
  *width = static_cast<int>(decoder.width);
  *height = static_cast<int>(decoder.height);
  return rgb;
}

// Every layout of the file checked against the specification: the signature, IHDR's fields,
// each chunk's CRC (IEND's is the constant every PNG ends with), IDAT chunks of at most 1 MiB
// whose data inflate (zlib checks the Adler-32) to exactly the up-filtered rows; and libpng
// reads the pixels back. For images of one row to many, flat and noisy, both compressions and
// 1 to 8 threads (so 1 to 8 bands).
TEST(PngWriter, FilesFollowThePngSpecificationForAnyThreadCount) {
  int cases = 0;
  for (const auto& [width, height] : {std::pair{1, 1}, {3, 1}, {1, 70}, {17, 33}, {800, 600}}) {
    for (const bool noisy : {false, true}) {
      const Image image = Pixels(width, height, 7u * width + height, noisy);
      for (const bool run_length : {true, false}) {
        for (const int threads : {1, 2, 3, 8}) {
          SCOPED_TRACE(::testing::Message() << width << "x" << height << " noisy " << noisy
                                            << " rle " << run_length << " threads " << threads);
          const std::string png = EncodePng(image, {.threads = threads, .run_length = run_length});
          ASSERT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
          const std::vector<Chunk> chunks = Chunks(png);
          ASSERT_GE(chunks.size(), 3u);
          EXPECT_EQ(chunks.front().type, "IHDR");
          const std::string& header = chunks.front().data;
          ASSERT_EQ(header.size(), 13u);
          EXPECT_EQ(Uint32At(header, 0), std::uint32_t(width));
          EXPECT_EQ(Uint32At(header, 4), std::uint32_t(height));
          EXPECT_EQ(header.substr(8), std::string("\x08\x02\x00\x00\x00", 5));
          EXPECT_EQ(chunks.back().type, "IEND");
          EXPECT_EQ(chunks.back().crc, 0xAE426082u);
          std::string stream;
          for (const Chunk& chunk : chunks) {
            const std::string typed = chunk.type + chunk.data;
            EXPECT_EQ(chunk.crc, crc32(0, reinterpret_cast<const Bytef*>(typed.data()),
                                       static_cast<uInt>(typed.size())));
            if (chunk.type != "IDAT") continue;
            EXPECT_LE(chunk.data.size(), std::size_t{1} << 20);
            stream += chunk.data;
          }
          const std::string expected = UpFiltered(image);
          std::string inflated(expected.size() + 1, '\0');
          uLongf size = inflated.size();
          ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(inflated.data()), &size,
                               reinterpret_cast<const Bytef*>(stream.data()), stream.size()),
                    Z_OK);
          inflated.resize(size);
          EXPECT_TRUE(inflated == expected);
          int w = 0, h = 0;
          EXPECT_EQ(DecodeWithLibpng(png, &w, &h), image.rgb);
          EXPECT_EQ(w, width);
          EXPECT_EQ(h, height);
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 80);
}

// The noisy 800x600 frame does not compress: its stream needs two IDAT chunks.
TEST(PngWriter, LongStreamsAreSplitIntoChunks) {
  const std::string png = EncodePng(Pixels(800, 600, 3, true), {.threads = 2});
  int idat = 0;
  for (const Chunk& chunk : Chunks(png)) idat += chunk.type == "IDAT";
  EXPECT_EQ(idat, 2);
}

TEST(PngWriter, AnImageOfNoPixelsHasNoPng) {
  EXPECT_EQ(EncodePng(Image{0, 5, {}}), "");
  EXPECT_EQ(EncodePng(Image{5, 0, {}}), "");
  int calls = 0;
  const PngSink count = [&](const unsigned char*, std::size_t) { return ++calls, true; };
  EXPECT_FALSE(WritePng(Image{0, 5, {}}, {}, count));
  EXPECT_FALSE(WritePng(Image{5, 0, {}}, {}, count));
  EXPECT_EQ(calls, 0);
}

// WritePng hands over the same bytes as EncodePng, in pieces: the framing, and each band's
// deflated bytes from where they lie (so at least one piece per band and chunk).
TEST(PngWriter, WrittenInPiecesTheFileIsEncodePngs) {
  for (const auto& [width, height, threads] :
       {std::tuple{1, 1, 1}, {17, 33, 3}, {800, 600, 2}, {800, 600, 1}}) {
    for (const bool noisy : {false, true}) {
      SCOPED_TRACE(::testing::Message()
                   << width << "x" << height << " noisy " << noisy << " threads " << threads);
      const Image image = Pixels(width, height, 11u * width + height, noisy);
      std::string joined;
      std::vector<std::size_t> pieces;
      EXPECT_TRUE(
          WritePng(image, {.threads = threads}, [&](const unsigned char* data, std::size_t size) {
            joined.append(reinterpret_cast<const char*>(data), size);
            pieces.push_back(size);
            return true;
          }));
      const std::string png = EncodePng(image, {.threads = threads});
      EXPECT_EQ(joined, png);
      int idat = 0;
      for (const Chunk& chunk : Chunks(png)) idat += chunk.type == "IDAT";
      // The signature; IHDR's head, data and CRC; per IDAT its head and CRC around the
      // zlib header, the bands and the Adler-32 it spans; IEND's head and CRC.
      const int bands = std::clamp(height / 32, 1, threads);
      EXPECT_GE(pieces.size(), std::size_t(1 + 3 + 2 * idat + 2 + bands + 2));
    }
  }
}

// A sink that says stop is not called again, and the answer is false.
TEST(PngWriter, ASinkThatStopsEndsTheWriting) {
  const Image image = Pixels(800, 600, 5, true);
  for (int stop_at = 1; stop_at <= 12; ++stop_at) {
    int calls = 0;
    EXPECT_FALSE(WritePng(image, {.threads = 2},
                          [&](const unsigned char*, std::size_t) { return ++calls < stop_at; }));
    EXPECT_EQ(calls, stop_at);
  }
}

}  // namespace
}  // namespace lancer::render
