#include "render/png_writer.h"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "base/parallel.h"
#include "render/deflate.h"

namespace lancer::render {
namespace {

constexpr int kFilterUp = 2;
// Bands are at least this many rows: fewer would cost more in restarted windows than the
// threads save.
constexpr int kMinBandRows = 32;
constexpr std::size_t kMaxChunk = std::size_t{1} << 20;

// Big-endian, as PNG numbers are.
unsigned char* PutUint32(unsigned char* out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) *out++ = static_cast<unsigned char>(v >> (24 - 8 * i));
  return out;
}

// The pieces of the zlib stream, in order, and where the next chunk's data starts in them.
struct StreamPieces {
  std::vector<std::pair<const unsigned char*, std::size_t>> pieces;
  std::size_t piece = 0, offset = 0;

  // Copies the next `size` bytes to out, adding them to *crc.
  unsigned char* Take(std::size_t size, unsigned char* out, uLong* crc) {
    while (size > 0) {
      const auto& [data, length] = pieces[piece];
      const std::size_t n = std::min(size, length - offset);
      std::memcpy(out, data + offset, n);
      *crc = crc32_z(*crc, out, n);
      out += n;
      size -= n;
      offset += n;
      if (offset == length) {
        ++piece;
        offset = 0;
      }
    }
    return out;
  }
};

// A chunk whose data the pieces give (or none): its length, type, data and the CRC-32 of type
// and data, written at out; returns the end.
unsigned char* PutChunk(unsigned char* out, const char (&type)[5], StreamPieces* data,
                        std::size_t size) {
  out = PutUint32(out, static_cast<std::uint32_t>(size));
  std::memcpy(out, type, 4);
  uLong crc = crc32(0, out, 4);
  out += 4;
  if (size > 0) out = data->Take(size, out, &crc);
  return PutUint32(out, static_cast<std::uint32_t>(crc));
}

// One band of rows [first, last): filtered, deflated as raw deflate blocks ending on a byte
// (or, for the last band, with the final block), and the Adler-32 of the filtered bytes.
struct Band {
  int first = 0, last = 0;
  ByteBuffer deflated;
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
  ByteBuffer& deflated = band->deflated;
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

// Rows per slice: about 64 KiB of filtered bytes, so that they are still in the cache when the
// encoder reads them (filtering the whole band first made encoding several times slower).
int SliceRows(std::size_t row) {
  return static_cast<int>(std::max<std::size_t>(1, (std::size_t{64} << 10) / row));
}

// The band as RunLengthDeflater blocks: its symbols counted slice by slice, then encoded slice
// by slice (the rows filtered again: cheaper than keeping the band's filtered bytes).
void RunLengthBand(const Image& image, bool final_band, Band* band) {
  const std::size_t row = static_cast<std::size_t>(image.width) * 3 + 1;
  const int slice_rows = SliceRows(row);
  std::vector<unsigned char> slice(row * static_cast<std::size_t>(slice_rows));
  band->filtered_size = row * static_cast<std::size_t>(band->last - band->first);
  band->adler = adler32(0, nullptr, 0);
  RunLengthDeflater deflater;
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) deflater.Begin(final_band, &band->deflated);
    for (int j = band->first; j < band->last; j += slice_rows) {
      const int end = std::min(band->last, j + slice_rows);
      FilterRows(image, j, end, slice.data());
      const std::size_t size = row * static_cast<std::size_t>(end - j);
      if (pass == 0) {
        band->adler = adler32_z(band->adler, slice.data(), size);
        deflater.Count(slice.data(), size);
      } else {
        deflater.Encode(slice.data(), size);
      }
    }
  }
  deflater.Finish();
  band->ok = true;
}

// The band deflated by zlib (level 3), a slice at a time.
void DeflateBand(const Image& image, const PngOptions& options, bool final_band, Band* band) {
  const std::size_t row = static_cast<std::size_t>(image.width) * 3 + 1;
  if (row > (std::size_t{1} << 30)) return;
  if (options.run_length) return RunLengthBand(image, final_band, band);
  const int slice_rows = SliceRows(row);
  std::vector<unsigned char> slice(row * static_cast<std::size_t>(slice_rows));
  z_stream stream{};
  if (deflateInit2(&stream, 3, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) return;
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
  // the Adler-32 of the whole; copied once, into the file's IDAT chunks.
  static constexpr unsigned char kZlibHeader[2] = {0x78, 0x01};
  StreamPieces stream;
  stream.pieces.emplace_back(kZlibHeader, 2);
  std::size_t stream_size = 2 + 4;
  uLong adler = adler32(0, nullptr, 0);
  for (const Band& band : parts) {
    if (!band.ok) return {};
    stream.pieces.emplace_back(band.deflated.data(), band.deflated.size());
    stream_size += band.deflated.size();
    adler = adler32_combine(adler, band.adler, static_cast<z_off_t>(band.filtered_size));
  }
  unsigned char trailer[4];
  PutUint32(trailer, static_cast<std::uint32_t>(adler));
  stream.pieces.emplace_back(trailer, 4);

  unsigned char header[13];
  PutUint32(header, static_cast<std::uint32_t>(image.width));
  PutUint32(header + 4, static_cast<std::uint32_t>(image.height));
  header[8] = 8;   // bits per channel
  header[9] = 2;   // RGB
  header[10] = 0;  // deflate
  header[11] = 0;  // adaptive filtering (a filter type per row)
  header[12] = 0;  // not interlaced
  StreamPieces ihdr;
  ihdr.pieces.emplace_back(header, sizeof header);
  const std::size_t chunks = (stream_size + kMaxChunk - 1) / kMaxChunk;
  std::string png(8 + (12 + sizeof header) + 12 * chunks + stream_size + 12, '\0');
  auto* out = reinterpret_cast<unsigned char*>(png.data());
  std::memcpy(out, "\x89PNG\r\n\x1a\n", 8);
  out = PutChunk(out + 8, "IHDR", &ihdr, sizeof header);
  for (std::size_t at = 0; at < stream_size; at += kMaxChunk)
    out = PutChunk(out, "IDAT", &stream, std::min(kMaxChunk, stream_size - at));
  PutChunk(out, "IEND", nullptr, 0);
  return png;
}

}  // namespace lancer::render
