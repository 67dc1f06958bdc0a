#pragma once

// A deflate encoder (RFC 1951) for the PNG writer, of one kind of block: Huffman codes made for
// the data (a dynamic block), and as its only matches the runs of one byte value (distance 1),
// the matches zlib's Z_RLE strategy finds. Filtered image rows are mostly such runs and
// literals; zlib spends its time on the Huffman coding of each symbol, which here is a table
// lookup and a shift into a 64-bit word, several times faster for files of the same size.
//
// Two passes over the same bytes, given in the same slices: Count sees every slice, then
// Encode sees them again, in the same order (a run never spans two slices, so both passes
// make the same symbols).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "base/uninitialised.h"

namespace lancer::render {

// An output buffer sized once for what will be written, not first cleared (base/uninitialised.h).
using ByteBuffer =
    std::vector<std::uint8_t, lancer::DefaultInitAllocator<std::allocator<std::uint8_t>>>;

class RunLengthDeflater {
 public:
  // Pass 1: the symbols of a slice counted (a block ends after the slice that brings it to
  // 16 K symbols: each block has codes of its own, which follow the image's regions).
  void Count(const std::uint8_t* data, std::size_t size);
  // Between the passes: the codes made from the counts, and room made in `out` (appended to).
  // With final_block the last block ends the stream; else the blocks end with an empty stored
  // block, so that they stop on a byte boundary and another deflate stream's blocks may follow
  // (zlib's sync flush).
  void Begin(bool final_block, ByteBuffer* out);
  // Pass 2: a slice's symbols appended (after its block's header, at a block's first slice).
  void Encode(const std::uint8_t* data, std::size_t size);
  // Ends the last block (and, unless final, adds the empty stored block).
  void Finish();

  static constexpr int kLiteralLengthCodes = 286;

 private:
  // A block: its counts, code lengths and how many slices it covers.
  struct Block {
    std::uint32_t frequency[kLiteralLengthCodes] = {};
    std::uint8_t length[kLiteralLengthCodes] = {};
    std::size_t symbols = 0, slices = 0;
  };
  static constexpr std::size_t kBlockSymbols = 16384;
  struct BitWriter;
  struct Header;
  template <class Emit>
  static void Symbols(const std::uint8_t* data, std::size_t size, Emit& emit);
  void PutBits(std::uint64_t bits, int count);
  void Reserve(std::size_t bytes);
  // A block's header, and its codes made ready for Encode; its end code.
  void StartBlock(const Block& block, bool final_block);
  void EndBlock();

  std::vector<Block> blocks_;
  std::size_t block_ = 0, slice_in_block_ = 0;    // where Encode is
  std::uint16_t code_[kLiteralLengthCodes] = {};  // the block's, bit-reversed as deflate sends them
  std::uint32_t literal_bits_[256] = {};          // for Encode: code | length << 16
  std::uint32_t run_bits_[259] = {};              // code, extra bits, distance | bit count << 24
  std::size_t largest_slice_ = 0;
  bool final_ = false;
  ByteBuffer* out_ = nullptr;
  std::size_t at_ = 0;  // the end of what is written in *out_
  std::uint64_t bit_buffer_ = 0;
  int bit_count_ = 0;
};

// Huffman code lengths of at most `limit` bits for symbols of these frequencies (0: unused,
// length 0), the tree full (Kraft sum 1) when two or more symbols are used; one used symbol
// gets length 1. Exposed for the tests.
void HuffmanLengths(const std::uint32_t* frequency, int symbols, int limit, std::uint8_t* length);

}  // namespace lancer::render
