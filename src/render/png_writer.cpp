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

  // Hands the next `size` bytes to the sink, where they are, adding them to *crc.
  bool Send(std::size_t size, const PngSink& sink, uLong* crc) {
    while (size > 0) {
      const auto& [data, length] = pieces[piece];
      const std::size_t n = std::min(size, length - offset);
      *crc = crc32_z(*crc, data + offset, n);
      if (!sink(data + offset, n)) return false;
      size -= n;
      offset += n;
      if (offset == length) {
        ++piece;
        offset = 0;
      }
    }
    return true;
  }
};

// A chunk whose data the pieces give (or none): its length and type, its data and the CRC-32
// of type and data, handed to the sink.
bool SendChunk(const char (&type)[5], StreamPieces* data, std::size_t size, const PngSink& sink) {
  unsigned char head[8];
  PutUint32(head, static_cast<std::uint32_t>(size));
  std::memcpy(head + 4, type, 4);
  uLong crc = crc32(0, head + 4, 4);
  if (!sink(head, sizeof head)) return false;
  if (size > 0 && !data->Send(size, sink, &crc)) return false;
  unsigned char tail[4];
  PutUint32(tail, static_cast<std::uint32_t>(crc));
  return sink(tail, sizeof tail);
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

// The file of an image: its rows deflated in bands, and the pieces the file is written from.
class EncodedPng {
 public:
  EncodedPng(const Image& image, const PngOptions& options) {
    if (image.width <= 0 || image.height <= 0) return;
    const int threads = options.threads > 0 ? options.threads : HardwareThreads();
    const int bands = std::clamp(image.height / kMinBandRows, 1, threads);
    parts_.resize(static_cast<std::size_t>(bands));
    for (int b = 0; b < bands; ++b) {
      parts_[b].first = static_cast<int>(static_cast<long long>(image.height) * b / bands);
      parts_[b].last = static_cast<int>(static_cast<long long>(image.height) * (b + 1) / bands);
    }
    RunOnThreads(bands, [&](int b) { DeflateBand(image, options, b == bands - 1, &parts_[b]); });

    // The zlib stream: a header (deflate, 32 KiB window; 0x7801 is a multiple of 31), the
    // bands, the Adler-32 of the whole.
    static constexpr unsigned char kZlibHeader[2] = {0x78, 0x01};
    stream_.pieces.emplace_back(kZlibHeader, 2);
    stream_size_ = 2 + 4;
    uLong adler = adler32(0, nullptr, 0);
    for (const Band& band : parts_) {
      if (!band.ok) return;
      stream_.pieces.emplace_back(band.deflated.data(), band.deflated.size());
      stream_size_ += band.deflated.size();
      adler = adler32_combine(adler, band.adler, static_cast<z_off_t>(band.filtered_size));
    }
    PutUint32(trailer_, static_cast<std::uint32_t>(adler));
    stream_.pieces.emplace_back(trailer_, 4);

    PutUint32(header_, static_cast<std::uint32_t>(image.width));
    PutUint32(header_ + 4, static_cast<std::uint32_t>(image.height));
    header_[8] = 8;   // bits per channel
    header_[9] = 2;   // RGB
    header_[10] = 0;  // deflate
    header_[11] = 0;  // adaptive filtering (a filter type per row)
    header_[12] = 0;  // not interlaced
    ok_ = true;
  }

  bool ok() const { return ok_; }
  std::size_t chunks() const { return (stream_size_ + kMaxChunk - 1) / kMaxChunk; }
  std::size_t size() const { return 8 + (12 + sizeof header_) + 12 * chunks() + stream_size_ + 12; }

  // The signature, IHDR, the stream in IDAT chunks of at most kMaxChunk, IEND.
  bool Send(const PngSink& sink) {
    static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (!sink(kSignature, sizeof kSignature)) return false;
    StreamPieces ihdr;
    ihdr.pieces.emplace_back(header_, sizeof header_);
    if (!SendChunk("IHDR", &ihdr, sizeof header_, sink)) return false;
    for (std::size_t at = 0; at < stream_size_; at += kMaxChunk)
      if (!SendChunk("IDAT", &stream_, std::min(kMaxChunk, stream_size_ - at), sink)) return false;
    return SendChunk("IEND", nullptr, 0, sink);
  }

 private:
  std::vector<Band> parts_;
  StreamPieces stream_;
  std::size_t stream_size_ = 0;
  unsigned char trailer_[4] = {};
  unsigned char header_[13] = {};
  bool ok_ = false;
};

}  // namespace

bool WritePng(const Image& image, const PngOptions& options, const PngSink& sink) {
  EncodedPng png(image, options);
  return png.ok() && png.Send(sink);
}

std::string EncodePng(const Image& image, const PngOptions& options) {
  EncodedPng encoded(image, options);
  if (!encoded.ok()) return {};
  std::string png;
  png.reserve(encoded.size());
  encoded.Send([&png](const unsigned char* data, std::size_t size) {
    png.append(reinterpret_cast<const char*>(data), size);
    return true;
  });
  return png;
}

}  // namespace lancer::render
