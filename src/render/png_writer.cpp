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

// Filters rows [first, last) into out (a filter byte, then each byte minus the one above it).
void FilterRows(const Image& image, int first, int last, unsigned char* out) {
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  for (int j = first; j < last; ++j) {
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
}

// Deflates what is in stream.next_in / avail_in with `flush`, into band->deflated from *out_at
// on (growing it if ever it must); the last status.
int DeflateInto(z_stream& stream, int flush, Band* band, std::size_t* out_at) {
  std::vector<unsigned char>& deflated = band->deflated;
  int status;
  do {
    if (*out_at == deflated.size()) deflated.resize(deflated.size() * 2 + 64);
    stream.next_out = deflated.data() + *out_at;
    stream.avail_out =
        static_cast<uInt>(std::min<std::size_t>(deflated.size() - *out_at, 1u << 30));
    const uInt room = stream.avail_out;
    status = deflate(&stream, flush);
    *out_at += room - stream.avail_out;
    if (status == Z_STREAM_ERROR) return status;
  } while (stream.avail_out == 0 || (flush == Z_FINISH && status != Z_STREAM_END));
  return status;
}

// The band's rows filtered and deflated a slice of about 64 KiB at a time, so that the filtered
// bytes are still in the cache when zlib reads them (filtering the whole band first made
// encoding several times slower).
void DeflateBand(const Image& image, const PngOptions& options, bool final_band, Band* band) {
  const std::size_t row = static_cast<std::size_t>(image.width) * 3 + 1;
  if (row > (std::size_t{1} << 30)) return;
  const int slice_rows = static_cast<int>(std::max<std::size_t>(1, (std::size_t{64} << 10) / row));
  std::vector<unsigned char> slice(row * static_cast<std::size_t>(slice_rows));
  z_stream stream{};
  const int level = options.run_length ? 1 : 3;
  const int strategy = options.run_length ? Z_RLE : Z_DEFAULT_STRATEGY;
  if (deflateInit2(&stream, level, Z_DEFLATED, -15, 8, strategy) != Z_OK) return;
  band->filtered_size = row * static_cast<std::size_t>(band->last - band->first);
  // deflateBound covers a finished stream; a sync flush adds at most one empty stored block.
  band->deflated.resize(deflateBound(&stream, band->filtered_size) + 16);
  band->adler = adler32(0, nullptr, 0);
  std::size_t out_at = 0;
  int status = Z_OK;
  for (int j = band->first; j < band->last && status != Z_STREAM_ERROR; j += slice_rows) {
    const int end = std::min(band->last, j + slice_rows);
    FilterRows(image, j, end, slice.data());
    const std::size_t size = row * static_cast<std::size_t>(end - j);
    band->adler = adler32_z(band->adler, slice.data(), size);
    stream.next_in = slice.data();
    stream.avail_in = static_cast<uInt>(size);
    const int flush = end < band->last ? Z_NO_FLUSH : final_band ? Z_FINISH : Z_SYNC_FLUSH;
    status = DeflateInto(stream, flush, band, &out_at);
  }
  // A sync flush that filled the output exactly is told "no progress" by the call after.
  const bool flushed = status == Z_OK || status == Z_BUF_ERROR;
  band->ok = (final_band ? status == Z_STREAM_END : flushed) && stream.avail_in == 0;
  band->deflated.resize(out_at);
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
