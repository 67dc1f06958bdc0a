#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "render/renderer.h"

namespace lancer::render {

struct PngOptions {
  // Threads that deflate the rows, each its own band of them; 0: HardwareThreads().
  int threads = 0;
  // The default: Lancer's run-length deflate (deflate.h: the matches of zlib's Z_RLE strategy,
  // runs of one byte, and Huffman codes per block of 16 K symbols; 3-4x faster than zlib's
  // Z_RLE, in files of about its size); false: zlib at level 3, its default strategy.
  bool run_length = true;
};

// The PNG file of an image, 8-bit RGB, with no colour-space chunk (the bytes are the colours).
// Every row is filtered 'up' (its difference from the row above), and the filtered rows are
// deflated in bands, one band per thread: each band is a run of whole deflate blocks ending on
// a byte (a sync flush), so the bands joined in order, behind one zlib header and before
// the Adler-32 of all the rows (adler32_combine), are one zlib stream, in IDAT chunks of at
// most 1 MiB. Any PNG decoder reads it; the pixels do not depend on the thread count. An image
// of zero pixels has no PNG: the answer is then empty.
std::string EncodePng(const Image& image, const PngOptions& options = {});

// Takes the bytes of a PNG file in order, a piece at a time; false stops the writing.
using PngSink = std::function<bool(const unsigned char* data, std::size_t size)>;

// EncodePng's file handed to `sink` in pieces: the chunks' framing, and the deflated bands
// where they are, not first joined into one buffer (a file to write: no copy of it, nor the
// first touches of its pages). False if the image has no pixels, or the rows could not be
// compressed, or the sink said stop.
bool WritePng(const Image& image, const PngOptions& options, const PngSink& sink);

}  // namespace lancer::render
