#include "render/deflate.h"

#include <emmintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

namespace lancer::render {
namespace {

static_assert(std::endian::native == std::endian::little, "the bit writer stores words");

constexpr int kEndOfBlock = 256;
constexpr int kMaxBits = 15;           // literal/length codes (RFC 1951, 3.2.7)
constexpr int kMaxCodeLengthBits = 7;  // the code-length alphabet's codes
constexpr int kCodeLengthCodes = 19;
constexpr std::size_t kMaxRun = 258;  // the longest match

// Length codes 257..285: the first length of each, and its extra bits (RFC 1951, 3.2.5).
constexpr std::array<int, 29> kLengthBase = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                             15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                             67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<int, 29> kLengthExtra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                              2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};

// For each match length 3..258: its length code's index (0..28) and the value of its extra bits.
struct LengthCode {
  std::uint8_t index, extra_value;
};
const std::array<LengthCode, kMaxRun + 1>& LengthCodes() {
  static const std::array<LengthCode, kMaxRun + 1> table = [] {
    std::array<LengthCode, kMaxRun + 1> t{};
    for (int index = 0; index < 29; ++index) {
      const int last = index == 28 ? 258 : kLengthBase[index + 1] - 1;
      for (int length = kLengthBase[index]; length <= last && length <= 258; ++length)
        t[length] = {static_cast<std::uint8_t>(index),
                     static_cast<std::uint8_t>(length - kLengthBase[index])};
    }
    t[258] = {28, 0};  // 258 has its own code (284 with all extra bits set would also say 258)
    return t;
  }();
  return table;
}

std::uint16_t Reversed(std::uint32_t code, int bits) {
  std::uint32_t out = 0;
  for (int i = 0; i < bits; ++i) out |= ((code >> i) & 1u) << (bits - 1 - i);
  return static_cast<std::uint16_t>(out);
}

// Canonical codes of these lengths (RFC 1951, 3.2.2), bit-reversed for sending.
void CanonicalCodes(const std::uint8_t* length, int symbols, std::uint16_t* code) {
  int count[kMaxBits + 1] = {};
  for (int s = 0; s < symbols; ++s) count[length[s]] += length[s] > 0;
  std::uint32_t next[kMaxBits + 1] = {};
  std::uint32_t value = 0;
  for (int bits = 1; bits <= kMaxBits; ++bits) {
    value = (value + static_cast<std::uint32_t>(count[bits - 1])) << 1;
    next[bits] = value;
  }
  for (int s = 0; s < symbols; ++s)
    code[s] = length[s] > 0 ? Reversed(next[length[s]]++, length[s]) : 0;
}

}  // namespace

void HuffmanLengths(const std::uint32_t* frequency, int symbols, int limit, std::uint8_t* length) {
  std::fill(length, length + symbols, 0);
  std::vector<std::uint64_t> weight(frequency, frequency + symbols);
  std::vector<int> used;
  for (int s = 0; s < symbols; ++s)
    if (weight[s] > 0) used.push_back(s);
  if (used.empty()) return;
  if (used.size() == 1) {
    length[used[0]] = 1;
    return;
  }
  const int n = static_cast<int>(used.size());
  std::vector<std::uint64_t> node(2 * n - 1);
  std::vector<int> parent(2 * n - 1), depth(2 * n - 1);
  for (;;) {
    std::sort(used.begin(), used.end(),
              [&](int a, int b) { return weight[a] != weight[b] ? weight[a] < weight[b] : a < b; });
    for (int i = 0; i < n; ++i) node[i] = weight[used[i]];
    // Two queues: the sorted leaves, and the merged nodes, which are made in increasing order.
    int leaf = 0, merged = n;
    const auto lightest = [&](int made) {
      if (leaf < n && (merged >= made || node[leaf] <= node[merged])) return leaf++;
      return merged++;
    };
    for (int made = n; made < 2 * n - 1; ++made) {
      const int a = lightest(made), b = lightest(made);
      node[made] = node[a] + node[b];
      parent[a] = parent[b] = made;
    }
    depth[2 * n - 2] = 0;
    int deepest = 0;
    for (int i = 2 * n - 3; i >= 0; --i) {
      depth[i] = depth[parent[i]] + 1;
      deepest = std::max(deepest, depth[i]);
    }
    if (deepest <= limit) {
      for (int i = 0; i < n; ++i) length[used[i]] = static_cast<std::uint8_t>(depth[i]);
      return;
    }
    // Too deep: flatten the weights and build again (all equal, the tree is balanced, and
    // 286 symbols need 9 bits).
    for (const int s : used) weight[s] = (weight[s] + 1) / 2;
  }
}

// A little-endian bit writer that stores a whole word at each step and moves on by the bytes
// it completed: no branch per symbol.
struct RunLengthDeflater::BitWriter {
  std::uint8_t* at;
  std::uint64_t buffer;
  int count;  // 0..7 between calls

  [[gnu::always_inline]] void Put(std::uint64_t bits, int n) {
    buffer |= bits << count;
    count += n;
    std::memcpy(at, &buffer, sizeof buffer);
    at += count >> 3;
    buffer >>= count & ~7;
    count &= 7;
  }
};

// Where the first run of 4 or more equal bytes starts in data[i, size), or size: 16 bytes at a
// time compared with the 16 after them (bit k of `equal`: byte i+k equals byte i+k+1), so
// that the literals before it are found without a branch each.
[[gnu::always_inline]] inline std::size_t NextRun(const std::uint8_t* data, std::size_t i,
                                                  std::size_t size) {
  for (; i + 17 <= size; i += 14) {
    const __m128i here = _mm_loadu_si128(reinterpret_cast<const __m128i*>(data + i));
    const __m128i next = _mm_loadu_si128(reinterpret_cast<const __m128i*>(data + i + 1));
    const unsigned equal = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(here, next)));
    // Three equalities in a row from bit k: a run of 4 from byte i+k (k < 14, within the 16).
    const unsigned starts = equal & (equal >> 1) & (equal >> 2) & 0x3fff;
    if (starts != 0) return i + static_cast<std::size_t>(__builtin_ctz(starts));
  }
  for (; i + 3 < size; ++i)
    if (data[i] == data[i + 1] && data[i] == data[i + 2] && data[i] == data[i + 3]) return i;
  return size;
}

template <class Emit>
[[gnu::always_inline]] inline void RunLengthDeflater::Symbols(const std::uint8_t* data,
                                                              std::size_t size, Emit& emit) {
  std::size_t i = 0;
  while (i < size) {
    // Literals up to the next run of 4 or more (shorter runs cost less as literals than a
    // literal and a match of 3), then the run: its first byte, and matches of the rest.
    const std::size_t start = NextRun(data, i, size);
    for (; i < start; ++i) emit.Literal(data[i]);
    if (start == size) break;
    const std::uint8_t value = data[start];
    std::size_t end = start + 4;
    while (end < size && data[end] == value) ++end;
    emit.Literal(value);
    std::size_t rest = end - start - 1;
    while (rest >= 3) {
      std::size_t length = std::min(rest, kMaxRun);
      if (rest - length != 0 && rest - length < 3) length = rest - 3;  // leave a whole match
      emit.Run(length);
      rest -= length;
    }
    for (std::size_t k = 0; k < rest; ++k) emit.Literal(value);
    i = end;
  }
}

void RunLengthDeflater::Count(const std::uint8_t* data, std::size_t size) {
  struct Counter {
    std::uint32_t* frequency;
    const std::array<LengthCode, kMaxRun + 1>& lengths;
    std::size_t symbols = 0;
    void Literal(std::uint8_t value) {
      ++frequency[value];
      ++symbols;
    }
    void Run(std::size_t length) {
      ++frequency[257 + lengths[length].index];
      ++symbols;
    }
  };
  // A new block at a slice's start once the last one holds kBlockSymbols: codes that follow
  // the image's regions (zlib ends its blocks at 16 K symbols too).
  if (blocks_.empty() || blocks_.back().symbols >= kBlockSymbols) blocks_.emplace_back();
  Block& block = blocks_.back();
  Counter counter{block.frequency, LengthCodes()};
  Symbols(data, size, counter);
  block.symbols += counter.symbols;
  ++block.slices;
  largest_slice_ = std::max(largest_slice_, size);
}

void RunLengthDeflater::Reserve(std::size_t bytes) {
  if (at_ + bytes > out_->size()) out_->resize(std::max(out_->size() * 2, at_ + bytes));
}

void RunLengthDeflater::PutBits(std::uint64_t bits, int count) {
  BitWriter writer{out_->data() + at_, bit_buffer_, bit_count_};
  writer.Put(bits, count);
  at_ = static_cast<std::size_t>(writer.at - out_->data());
  bit_buffer_ = writer.buffer;
  bit_count_ = writer.count;
}

// The header of a dynamic block (RFC 1951, 3.2.7) for these literal/length code lengths: one
// distance code, distance 1, of one bit, then the lengths of both alphabets as one sequence of
// code-length symbols (16 repeats the last length 3-6 times, 17 and 18 give 3-10 and 11-138
// zeros), themselves Huffman-coded.
struct RunLengthDeflater::Header {
  struct Symbol {
    std::uint8_t code, extra_bits, extra;
  };
  int literal_codes = kLiteralLengthCodes, header_codes = kCodeLengthCodes;
  std::vector<Symbol> sequence;
  std::uint8_t code_length_length[kCodeLengthCodes];
  std::uint16_t code_length_code[kCodeLengthCodes];
  static constexpr int kOrder[kCodeLengthCodes] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                                   11, 4,  12, 3, 13, 2, 14, 1, 15};

  explicit Header(const std::uint8_t* length) {
    while (literal_codes > 257 && length[literal_codes - 1] == 0) --literal_codes;
    std::vector<std::uint8_t> lengths(length, length + literal_codes);
    lengths.push_back(1);
    for (std::size_t i = 0; i < lengths.size();) {
      std::size_t run = 1;
      while (i + run < lengths.size() && lengths[i + run] == lengths[i]) ++run;
      Add(lengths[i], run);
      i += run;
    }
    std::uint32_t frequency[kCodeLengthCodes] = {};
    for (const Symbol& s : sequence) ++frequency[s.code];
    // zlib's inflate takes no code of one symbol for code lengths: a second one.
    if (std::count(frequency, frequency + kCodeLengthCodes, 0u) == kCodeLengthCodes - 1)
      ++frequency[frequency[0] == 0 ? 0 : 1];
    HuffmanLengths(frequency, kCodeLengthCodes, kMaxCodeLengthBits, code_length_length);
    CanonicalCodes(code_length_length, kCodeLengthCodes, code_length_code);
    while (header_codes > 4 && code_length_length[kOrder[header_codes - 1]] == 0) --header_codes;
  }

  // `run` lengths of `value`.
  void Add(std::uint8_t value, std::size_t run) {
    std::size_t left = run;
    if (value == 0) {
      for (; left >= 11; left -= std::min<std::size_t>(left, 138))
        sequence.push_back(
            {18, 7, static_cast<std::uint8_t>(std::min<std::size_t>(left, 138) - 11)});
      if (left >= 3) {
        sequence.push_back({17, 3, static_cast<std::uint8_t>(left - 3)});
        left = 0;
      }
    } else {
      sequence.push_back({value, 0, 0});
      for (--left; left >= 3; left -= std::min<std::size_t>(left, 6))
        sequence.push_back({16, 2, static_cast<std::uint8_t>(std::min<std::size_t>(left, 6) - 3)});
    }
    for (; left > 0; --left) sequence.push_back({value, 0, 0});
  }

  std::uint64_t Bits() const {
    std::uint64_t bits = 3 + 5 + 5 + 4 + 3 * static_cast<std::uint64_t>(header_codes);
    for (const Symbol& s : sequence) bits += code_length_length[s.code] + s.extra_bits;
    return bits;
  }
};

void RunLengthDeflater::Begin(bool final_block, ByteBuffer* out) {
  final_ = final_block;
  out_ = out;
  at_ = out->size();
  if (blocks_.empty()) blocks_.emplace_back();  // no data: one block of an end code alone
  // Every block's codes from its counts, and so the size of it all: one allocation, with
  // room for Encode's allowance of a slice (two bytes a byte) past it.
  std::uint64_t bits = 0;
  for (Block& block : blocks_) {
    std::uint32_t* frequency = block.frequency;
    frequency[kEndOfBlock] = 1;
    // zlib's inflate takes a code of one symbol for literals and lengths, but a second one
    // keeps every code complete.
    if (std::count(frequency, frequency + kLiteralLengthCodes, 0u) == kLiteralLengthCodes - 1)
      frequency[0] = 1;
    HuffmanLengths(frequency, kLiteralLengthCodes, kMaxBits, block.length);
    bits += Header(block.length).Bits() + block.length[kEndOfBlock];
    for (int v = 0; v < 256; ++v) bits += std::uint64_t{frequency[v]} * block.length[v];
    for (int i = 0; i < 29; ++i)
      bits += std::uint64_t{frequency[257 + i]} * (block.length[257 + i] + kLengthExtra[i] + 1);
  }
  Reserve(bits / 8 + 2 * largest_slice_ + 64);
}

void RunLengthDeflater::StartBlock(const Block& block, bool final_block) {
  CanonicalCodes(block.length, kLiteralLengthCodes, code_);
  for (int v = 0; v < 256; ++v) literal_bits_[v] = code_[v] | std::uint32_t{block.length[v]} << 16;
  for (std::size_t length = 3; length <= kMaxRun; ++length) {
    const LengthCode c = LengthCodes()[length];
    const int symbol = 257 + c.index;
    // The length code, its extra bits, then distance code 0 (one 0 bit): at most 21 bits.
    const int bits = block.length[symbol];
    run_bits_[length] = (code_[symbol] | std::uint32_t{c.extra_value} << bits) |
                        std::uint32_t(bits + kLengthExtra[c.index] + 1) << 24;
  }
  const Header header(block.length);
  Reserve(header.Bits() / 8 + 16);
  PutBits(final_block ? 1 : 0, 1);
  PutBits(2, 2);  // dynamic Huffman codes
  PutBits(static_cast<std::uint64_t>(header.literal_codes - 257), 5);
  PutBits(0, 5);  // one distance code
  PutBits(static_cast<std::uint64_t>(header.header_codes - 4), 4);
  for (int i = 0; i < header.header_codes; ++i)
    PutBits(header.code_length_length[Header::kOrder[i]], 3);
  for (const Header::Symbol& s : header.sequence) {
    PutBits(header.code_length_code[s.code], header.code_length_length[s.code]);
    if (s.extra_bits > 0) PutBits(s.extra, s.extra_bits);
  }
}

void RunLengthDeflater::Encode(const std::uint8_t* data, std::size_t size) {
  if (slice_in_block_ == 0) StartBlock(blocks_[block_], final_ && block_ + 1 == blocks_.size());
  // A byte is at most one literal of 15 bits: under two bytes of output (and the writer stores
  // 8 bytes at a time).
  Reserve(2 * size + 16);
  // Each symbol's bits and their count in one word, looked up once per symbol; the writer's
  // state in locals (stores through a byte pointer would otherwise reload members).
  struct Encoder {
    BitWriter writer;
    const std::uint32_t* literal;  // code | length << 16
    const std::uint32_t* run;      // for each length: its code, extra bits and distance code
    [[gnu::always_inline]] void Literal(std::uint8_t value) {
      writer.Put(literal[value] & 0xffff, static_cast<int>(literal[value] >> 16));
    }
    [[gnu::always_inline]] void Run(std::size_t length) {
      writer.Put(run[length] & 0xffffff, static_cast<int>(run[length] >> 24));
    }
  };
  Encoder encoder{{out_->data() + at_, bit_buffer_, bit_count_}, literal_bits_, run_bits_};
  Symbols(data, size, encoder);
  at_ = static_cast<std::size_t>(encoder.writer.at - out_->data());
  bit_buffer_ = encoder.writer.buffer;
  bit_count_ = encoder.writer.count;
  if (++slice_in_block_ == blocks_[block_].slices) EndBlock();
}

void RunLengthDeflater::EndBlock() {
  Reserve(16);
  PutBits(code_[kEndOfBlock], blocks_[block_].length[kEndOfBlock]);
  ++block_;
  slice_in_block_ = 0;
}

void RunLengthDeflater::Finish() {
  if (block_ < blocks_.size()) {  // no slice at all: the one block, empty
    StartBlock(blocks_[block_], final_);
    EndBlock();
  }
  Reserve(32);
  if (!final_) PutBits(0, 3);  // an empty stored block: its header, then LEN 0, NLEN 0xffff
  if (bit_count_ > 0) {
    (*out_)[at_++] = static_cast<std::uint8_t>(bit_buffer_);  // the last bits, padded
    bit_count_ = 0;
  }
  bit_buffer_ = 0;
  if (!final_) {
    const std::uint8_t stored[4] = {0x00, 0x00, 0xff, 0xff};
    std::memcpy(out_->data() + at_, stored, 4);
    at_ += 4;
  }
  out_->resize(at_);
}

}  // namespace lancer::render
