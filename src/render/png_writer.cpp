#include "render/png_writer.h"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "base/parallel.h"

namespace lancer::render {
namespace {

constexpr int kFilterUp = 2;
// Bands are at least this many rows: fewer would cost more in restarted windows than the
// threads save.
constexpr int kMinBandRows = 32;
constexpr std::size_t kMaxChunk = std::size_t{1} << 20;

void PutUint32(std::string* out, std::uint32_t v) {
  const char bytes[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                         static_cast<char>(v >> 8), static_cast<char>(v)};
  out->append(bytes, 4);
}

// A chunk: its length, type, data and the CRC-32 of type and data.
void PutChunk(std::string* out, const char (&type)[5], const unsigned char* data,
              std::size_t size) {
  PutUint32(out, static_cast<std::uint32_t>(size));
  out->append(type, 4);
  out->append(reinterpret_cast<const char*>(data), size);
  uLong crc = crc32(0, reinterpret_cast<const Bytef*>(type), 4);
  if (size > 0) crc = crc32_z(crc, data, size);
  PutUint32(out, static_cast<std::uint32_t>(crc));
}

// One band of rows [first, last): filtered, deflated as raw deflate blocks ending on a byte
// (or, for the last band, with the final block), and the Adler-32 of the filtered bytes.
struct Band {
  int first = 0, last = 0;
  std::vector<unsigned char> deflated;
  uLong adler = 0;
  std::size_t filtered_size = 0;
  bool ok = false;
};

void DeflateBand(const Image& image, const PngOptions& options, bool final_band, Band* band) {
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  std::vector<unsigned char> filtered((row + 1) *
                                      static_cast<std::size_t>(band->last - band->first));
  unsigned char* out = filtered.data();
  for (int j = band->first; j < band->last; ++j) {
    const std::uint8_t* pixels = image.rgb.data() + row * static_cast<std::size_t>(j);
    *out++ = kFilterUp;
    if (j == 0) {
      std::copy(pixels, pixels + row, out);  // the row above the first is zeros
    } else {
      const std::uint8_t* above = pixels - row;
      for (std::size_t i = 0; i < row; ++i)
        out[i] = static_cast<unsigned char>(pixels[i] - above[i]);
    }
    out += row;
  }
  band->filtered_size = filtered.size();
  band->adler = adler32_z(adler32(0, nullptr, 0), filtered.data(), filtered.size());
  z_stream stream{};
  const int level = options.run_length ? 1 : 3;
  const int strategy = options.run_length ? Z_RLE : Z_DEFAULT_STRATEGY;
  if (deflateInit2(&stream, level, Z_DEFLATED, -15, 8, strategy) != Z_OK) return;
  // deflateBound covers a finished stream; a sync flush adds at most one empty stored block.
  // zlib counts in 32 bits: the input goes in slices, the output grows if ever it must.
  std::vector<unsigned char>& deflated = band->deflated;
  deflated.resize(deflateBound(&stream, filtered.size()) + 16);
  constexpr std::size_t kSlice = std::size_t{1} << 30;
  std::size_t in_left = filtered.size(), out_at = 0;
  stream.next_in = filtered.data();
  int status = Z_OK;
  do {
    const auto in_now = static_cast<uInt>(std::min(in_left, kSlice));
    stream.avail_in = in_now;
    in_left -= in_now;
    const int flush = in_left > 0 ? Z_NO_FLUSH : final_band ? Z_FINISH : Z_SYNC_FLUSH;
    do {
      if (out_at == deflated.size()) deflated.resize(deflated.size() * 2 + 64);
      stream.next_out = deflated.data() + out_at;
      stream.avail_out = static_cast<uInt>(std::min(deflated.size() - out_at, kSlice));
      const uInt room = stream.avail_out;
      status = deflate(&stream, flush);
      out_at += room - stream.avail_out;
      if (status == Z_STREAM_ERROR) break;
    } while (stream.avail_out == 0 || (flush == Z_FINISH && status != Z_STREAM_END));
  } while (in_left > 0 && status != Z_STREAM_ERROR);
  // A sync flush that filled the output exactly is told "no progress" by the call after.
  const bool flushed = status == Z_OK || status == Z_BUF_ERROR;
  band->ok = (final_band ? status == Z_STREAM_END : flushed) && stream.avail_in == 0;
  deflated.resize(out_at);
  deflateEnd(&stream);
}

}  // namespace

std::string EncodePng(const Image& image, const PngOptions& options) {
  if (image.width <= 0 || image.height <= 0) return {};
  const int threads = options.threads > 0 ? options.threads : HardwareThreads();
  const int bands = std::clamp(image.height / kMinBandRows, 1, threads);
  std::vector<Band> parts(static_cast<std::size_t>(bands));
  for (int b = 0; b < bands; ++b) {
    parts[b].first = static_cast<int>(static_cast<long long>(image.height) * b / bands);
    parts[b].last = static_cast<int>(static_cast<long long>(image.height) * (b + 1) / bands);
  }
  RunOnThreads(bands, [&](int b) { DeflateBand(image, options, b == bands - 1, &parts[b]); });

  // The zlib stream: a header (deflate, 32 KiB window; 0x7801 is a multiple of 31), the bands,
  // the Adler-32 of the whole.
  std::string stream = {'\x78', '\x01'};
  uLong adler = adler32(0, nullptr, 0);
  for (const Band& band : parts) {
    if (!band.ok) return {};
    stream.append(reinterpret_cast<const char*>(band.deflated.data()), band.deflated.size());
    adler = adler32_combine(adler, band.adler, static_cast<z_off_t>(band.filtered_size));
  }
  PutUint32(&stream, static_cast<std::uint32_t>(adler));

  std::string png = "\x89PNG\r\n\x1a\n";
  unsigned char header[13];
  const auto put = [&](int at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) header[at + i] = static_cast<unsigned char>(v >> (24 - 8 * i));
  };
  put(0, static_cast<std::uint32_t>(image.width));
  put(4, static_cast<std::uint32_t>(image.height));
  header[8] = 8;   // bits per channel
  header[9] = 2;   // RGB
  header[10] = 0;  // deflate
  header[11] = 0;  // adaptive filtering (a filter type per row)
  header[12] = 0;  // not interlaced
  PutChunk(&png, "IHDR", header, sizeof header);
  const auto* data = reinterpret_cast<const unsigned char*>(stream.data());
  for (std::size_t at = 0; at < stream.size(); at += kMaxChunk)
    PutChunk(&png, "IDAT", data + at, std::min(kMaxChunk, stream.size() - at));
  PutChunk(&png, "IEND", nullptr, 0);
  return png;
}

}  // namespace lancer::render
