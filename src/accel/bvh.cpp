#include "accel/bvh.h"

#include <emmintrin.h>

#include <algorithm>
#include <cstring>
#include <thread>

#include "base/parallel.h"

namespace lancer::accel {
namespace {

constexpr int kBins = 16;
// Below this depth the build uses SAH splits; beyond it, median splits bound the depth.
constexpr int kSahDepthLimit = 64;
// Subtrees smaller than this are built on the thread that reached them.
constexpr std::size_t kParallelThreshold = 4096;
// SAH cost of one traversal step, relative to one primitive test.
constexpr float kTraversalCost = 1.0f;

// A primitive's box as two SSE registers; lane 3 of lo carries the primitive index, lane 3
// of both is ignored by every bound computation.
struct alignas(16) PrimRef {
  __m128 lo, hi;
  std::uint32_t Index() const {
    return static_cast<std::uint32_t>(
        _mm_cvtsi128_si32(_mm_castps_si128(_mm_shuffle_ps(lo, lo, 3))));
  }
  // Twice the centre. The index bits are masked off first: as a float they are a denormal,
  // and arithmetic on denormals costs a microcode assist (masking made the build 1.6x faster).
  __m128 Centroid() const {
    const __m128 xyz = _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0));
    return _mm_add_ps(_mm_and_ps(lo, xyz), hi);
  }
};

struct Box4 {
  __m128 lo = _mm_set1_ps(std::numeric_limits<float>::infinity());
  __m128 hi = _mm_set1_ps(-std::numeric_limits<float>::infinity());
  void Grow(__m128 l, __m128 h) {
    lo = _mm_min_ps(lo, l);
    hi = _mm_max_ps(hi, h);
  }
  void Grow(const Box4& b) { Grow(b.lo, b.hi); }
  void Grow(__m128 p) { Grow(p, p); }
  float Lane(__m128 v, int k) const {
    alignas(16) float f[4];
    _mm_store_ps(f, v);
    return f[k];
  }
  float Lo(int k) const { return Lane(lo, k); }
  float Hi(int k) const { return Lane(hi, k); }
  // dx*dy + dy*dz + dz*dx, kept in registers (this runs ~100 times per node). Lane 3 is
  // masked before the subtraction: it may hold primitive index bits, i.e. a denormal.
  float HalfArea() const {
    const __m128 xyz = _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0));
    const __m128 d =
        _mm_max_ps(_mm_sub_ps(_mm_and_ps(hi, xyz), _mm_and_ps(lo, xyz)), _mm_setzero_ps());
    const __m128 p = _mm_mul_ps(d, _mm_shuffle_ps(d, d, _MM_SHUFFLE(3, 0, 2, 1)));
    const __m128 sum = _mm_add_ss(_mm_add_ss(p, _mm_shuffle_ps(p, p, 1)), _mm_shuffle_ps(p, p, 2));
    return _mm_cvtss_f32(sum);
  }
};

// Bounds of the primitives and of their centroids (as lo + hi, twice the centre).
struct RangeInfo {
  Box4 bounds;
  Box4 centroids;
};

RangeInfo Measure(const PrimRef* refs, std::size_t count) {
  RangeInfo info;
  for (std::size_t i = 0; i < count; ++i) {
    info.bounds.Grow(refs[i].lo, refs[i].hi);
    info.centroids.Grow(refs[i].Centroid());
  }
  return info;
}

struct Split {
  std::size_t middle = 0;  // number of primitives going left; 0 = make a leaf
  int axis = 0;
  RangeInfo left, right;
};

// Bin indices of a centroid along the three axes (lane 3 meaningless).
struct Binner {
  __m128 origin, scale;
  __m128 last;
  Binner(const Box4& centroids, int bins) {
    origin = centroids.lo;
    last = _mm_set1_ps(static_cast<float>(bins - 1));
    alignas(16) float s[4] = {0, 0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      const float extent = centroids.Hi(k) - centroids.Lo(k);
      s[k] = extent > 0 ? bins * (1 - 1e-6f) / extent : 0;
    }
    scale = _mm_load_ps(s);
  }
  __m128i Bins(__m128 centroid) const {
    __m128 b = _mm_mul_ps(_mm_sub_ps(centroid, origin), scale);
    b = _mm_min_ps(_mm_max_ps(b, _mm_setzero_ps()), last);
    return _mm_cvttps_epi32(b);
  }
};

// Chooses how to split refs[0, count): binned SAH, or a median split when the SAH cannot
// separate the centroids or the tree is getting too deep. middle == 0 means "make a leaf".
// Partitions refs accordingly.
Split ChooseSplit(PrimRef* refs, std::size_t count, const RangeInfo& info, int depth,
                  int max_leaf_size, int leaf_block) {
  const auto tests = [leaf_block](std::uint32_t n) {
    return static_cast<float>((n + leaf_block - 1) / leaf_block);
  };
  Split split;
  if (count <= 1) return split;
  // A leaf that one test covers costs 1, never more than a split (>= kTraversalCost = 1).
  if (count <= static_cast<std::size_t>(max_leaf_size) &&
      tests(static_cast<std::uint32_t>(count)) <= kTraversalCost)
    return split;
  int widest = 0;
  float widest_extent = -1;
  for (int k = 0; k < 3; ++k) {
    const float extent = info.centroids.Hi(k) - info.centroids.Lo(k);
    if (extent > widest_extent) {
      widest_extent = extent;
      widest = k;
    }
  }
  if (depth < kSahDepthLimit && widest_extent > 0) {
    // Small ranges use as many bins as primitives: the fixed cost of binning dominates there.
    const int bin_count =
        static_cast<int>(std::min<std::size_t>(kBins, std::max<std::size_t>(count, 2)));
    const Binner binner(info.centroids, bin_count);
    // Plain storage, initialised only for the bins in use.
    struct BinBox {
      __m128 lo, hi;
      void Grow(__m128 l, __m128 h) {
        lo = _mm_min_ps(lo, l);
        hi = _mm_max_ps(hi, h);
      }
    };
    // Two sets of bins, for even and odd primitives: neighbours in the array are often
    // neighbours in space, and with one set each update of a bin would wait on the store of
    // the last one (store forwarding); the sets are merged before the sweep.
    BinBox bins[2][3][kBins];
    std::uint32_t counts[2][3][kBins];
    const int sets = count >= 64 ? 2 : 1;
    for (int s = 0; s < sets; ++s)
      for (int k = 0; k < 3; ++k)
        for (int b = 0; b < bin_count; ++b) {
          bins[s][k][b] = {Box4().lo, Box4().hi};
          counts[s][k][b] = 0;
        }
    const auto add = [&](int s, const PrimRef& ref) {
      alignas(16) std::int32_t b[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(b), binner.Bins(ref.Centroid()));
      const __m128 lo = ref.lo, hi = ref.hi;
      bins[s][0][b[0]].Grow(lo, hi);
      bins[s][1][b[1]].Grow(lo, hi);
      bins[s][2][b[2]].Grow(lo, hi);
      ++counts[s][0][b[0]];
      ++counts[s][1][b[1]];
      ++counts[s][2][b[2]];
    };
    std::size_t i = 0;
    if (sets == 2) {
      for (; i + 1 < count; i += 2) {
        add(0, refs[i]);
        add(1, refs[i + 1]);
      }
      for (int k = 0; k < 3; ++k)
        for (int b = 0; b < bin_count; ++b) {
          bins[0][k][b].Grow(bins[1][k][b].lo, bins[1][k][b].hi);
          counts[0][k][b] += counts[1][k][b];
        }
    }
    for (; i < count; ++i) add(0, refs[i]);
    float best_cost = std::numeric_limits<float>::infinity();
    int best_axis = -1, best_bin = 0;
    for (int k = 0; k < 3; ++k) {
      if (info.centroids.Hi(k) - info.centroids.Lo(k) <= 0) continue;
      // Sweep from the right, then from the left, costing each of the kBins - 1 planes.
      float right_cost[kBins];
      Box4 right_bounds;
      std::uint32_t right_count = 0;
      for (int b = bin_count - 1; b > 0; --b) {
        right_bounds.Grow(bins[0][k][b].lo, bins[0][k][b].hi);
        right_count += counts[0][k][b];
        right_cost[b] = right_bounds.HalfArea() * tests(right_count);
      }
      Box4 left_bounds;
      std::uint32_t left_count = 0;
      for (int b = 0; b < bin_count - 1; ++b) {
        left_bounds.Grow(bins[0][k][b].lo, bins[0][k][b].hi);
        left_count += counts[0][k][b];
        if (left_count == 0 || left_count == count) continue;
        const float cost = left_bounds.HalfArea() * tests(left_count) + right_cost[b + 1];
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = k;
          best_bin = b;
        }
      }
    }
    if (best_axis >= 0) {
      const float area = info.bounds.HalfArea();
      const float leaf_cost = tests(static_cast<std::uint32_t>(count));
      const float split_cost = kTraversalCost + (area > 0 ? best_cost / area : leaf_cost);
      if (count <= static_cast<std::size_t>(max_leaf_size) && split_cost >= leaf_cost) return split;
      const int k = best_axis;
      // A primitive goes left when its bin along k is at most best_bin: one compare of the
      // bins (lane k of the mask).
      const __m128i best = _mm_set1_epi32(best_bin);
      const int lane = 1 << k;
      auto goes_left = [&](__m128 centroid) {
        return (_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(binner.Bins(centroid), best))) &
                lane) == 0;
      };
      // Partitioned without a branch per primitive, whose side is as unpredictable as the
      // input's order (the Hoare partition's mispredicted branches cost a build of randomly
      // ordered spheres ~20 %): each primitive is swapped to the end of the left part, which
      // grows by one when it goes left. The children's centroid bounds are gathered on the
      // way, the centroid blended with an empty bound on the side it does not go to. Which
      // primitives go left, and so every node's bounds, does not depend on their order.
      const Box4 empty;
      const auto pick = [](__m128 mask, __m128 a, __m128 b) {
        return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
      };
      Box4 left_centroids, right_centroids;
      std::size_t left = 0;
      for (std::size_t i = 0; i < count; ++i) {
        const PrimRef ref = refs[i];
        const __m128 c = ref.Centroid();
        const int goes = goes_left(c) ? 1 : 0;
        const __m128 to_left = _mm_castsi128_ps(_mm_set1_epi32(-goes));
        left_centroids.Grow(pick(to_left, c, empty.lo), pick(to_left, c, empty.hi));
        right_centroids.Grow(pick(to_left, empty.lo, c), pick(to_left, empty.hi, c));
        refs[i] = refs[left];
        refs[left] = ref;
        left += static_cast<std::size_t>(goes);
      }
      split.left.centroids = left_centroids;
      split.right.centroids = right_centroids;
      split.middle = left;
      split.axis = k;
      for (int b = 0; b < bin_count; ++b)
        (b <= best_bin ? split.left : split.right).bounds.Grow(bins[0][k][b].lo, bins[0][k][b].hi);
      return split;
    }
  }
  if (count <= static_cast<std::size_t>(max_leaf_size)) return split;
  // Identical centroids or too deep: split by position along the widest axis.
  split.middle = count / 2;
  split.axis = widest;
  alignas(16) float lanes[4];
  auto key = [&](const PrimRef& r) {
    _mm_store_ps(lanes, r.Centroid());
    return lanes[widest];
  };
  std::nth_element(refs, refs + split.middle, refs + count,
                   [&](const PrimRef& a, const PrimRef& b) {
                     const float ka = key(a);
                     return ka < key(b);
                   });
  split.left = Measure(refs, split.middle);
  split.right = Measure(refs + split.middle, count - split.middle);
  return split;
}

class Builder {
 public:
  Builder(PrimRef* refs, int max_leaf_size, int leaf_block)
      : refs_(refs), max_leaf_size_(max_leaf_size), leaf_block_(leaf_block) {}

  // Appends the subtree of refs[begin, end) to `nodes` in depth-first order. Interior nodes'
  // `index` is relative to nodes' start. Spawns threads while parallel_depth > 0.
  void Build(std::size_t begin, std::size_t end, const RangeInfo& info, int depth,
             int parallel_depth, LargeVector<BvhNode>& nodes) const {
    const std::size_t self = nodes.size();
    nodes.emplace_back();
    BvhNode node{};
    for (int k = 0; k < 3; ++k) {
      node.lo[k] = info.bounds.Lo(k);
      node.hi[k] = info.bounds.Hi(k);
    }
    const Split split =
        ChooseSplit(refs_ + begin, end - begin, info, depth, max_leaf_size_, leaf_block_);
    if (split.middle == 0) {
      node.index = static_cast<std::uint32_t>(begin);
      node.count = static_cast<std::uint16_t>(end - begin);
      nodes[self] = node;
      return;
    }
    const std::size_t middle = begin + split.middle;
    node.axis = static_cast<std::uint8_t>(split.axis);
    if (parallel_depth > 0 && end - begin >= kParallelThreshold) {
      LargeVector<BvhNode> second_nodes;
      second_nodes.reserve(2 * (end - middle) - 1);
      std::thread second_thread(
          [&] { Build(middle, end, split.right, depth + 1, parallel_depth - 1, second_nodes); });
      Build(begin, middle, split.left, depth + 1, parallel_depth - 1, nodes);
      second_thread.join();
      const std::size_t base = nodes.size();
      node.index = static_cast<std::uint32_t>(base);
      nodes.reserve(base + second_nodes.size());
      for (BvhNode child : second_nodes) {
        if (child.count == 0) child.index += static_cast<std::uint32_t>(base);
        nodes.push_back(child);
      }
    } else {
      Build(begin, middle, split.left, depth + 1, 0, nodes);
      node.index = static_cast<std::uint32_t>(nodes.size());
      Build(middle, end, split.right, depth + 1, 0, nodes);
    }
    nodes[self] = node;
  }

 private:
  PrimRef* refs_;
  int max_leaf_size_;
  int leaf_block_;
};

}  // namespace

Bvh Bvh::Build(std::span<const Aabb> bounds, const BuildOptions& options) {
  return Build(
      bounds.size(), [bounds](std::size_t i) { return bounds[i]; }, options);
}

Bvh Bvh::Build(std::size_t count, const std::function<Aabb(std::size_t)>& bounds_of,
               const BuildOptions& options) {
  Bvh bvh;
  if (count == 0) return bvh;
  LargeVector<PrimRef> refs(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Aabb b = bounds_of(i);
    std::uint32_t index = static_cast<std::uint32_t>(i);
    float index_bits;
    std::memcpy(&index_bits, &index, sizeof index_bits);
    refs[i].lo = _mm_setr_ps(b.lo[0], b.lo[1], b.lo[2], index_bits);
    refs[i].hi = _mm_setr_ps(b.hi[0], b.hi[1], b.hi[2], 0);
  }
  const int threads = options.threads > 0 ? options.threads : HardwareThreads();
  int parallel_depth = 0;
  // One level more than log2(threads), so that uneven splits still keep every core busy.
  while ((1 << parallel_depth) < threads) ++parallel_depth;
  if (threads > 1) ++parallel_depth;
  const int max_leaf_size = std::clamp(options.max_leaf_size, 1, 255);
  const RangeInfo info = Measure(refs.data(), refs.size());
  // The most nodes a binary tree over n primitives can have; the untouched part of the
  // reservation costs address space only, and the vector never has to grow (and copy).
  bvh.nodes.reserve(2 * refs.size() - 1);
  Builder(refs.data(), max_leaf_size, std::clamp(options.leaf_block, 1, max_leaf_size))
      .Build(0, refs.size(), info, 0, parallel_depth, bvh.nodes);
  bvh.order.resize(refs.size());
  for (std::size_t i = 0; i < refs.size(); ++i) bvh.order[i] = refs[i].Index();
  return bvh;
}

namespace {

float HalfArea(const BvhNode& node) {
  const float dx = node.hi[0] - node.lo[0], dy = node.hi[1] - node.lo[1],
              dz = node.hi[2] - node.lo[2];
  return dx * dy + dy * dz + dz * dx;
}

// Appends the W-wide node for binary node `root` (and, depth first, its subtree) to `out`.
template <int W, class Node>
void Collapse(const LargeVector<BvhNode>& binary, std::uint32_t root, LargeVector<Node>& out) {
  const std::size_t self = out.size();
  out.emplace_back();
  std::uint32_t children[W];
  int count = 0;
  if (binary[root].count > 0) {
    children[count++] = root;
  } else {
    children[count++] = root + 1;
    children[count++] = binary[root].index;
    // Open the interior child of largest area until there are W.
    while (count < W) {
      int widest = -1;
      float widest_area = -1;
      for (int i = 0; i < count; ++i) {
        const BvhNode& c = binary[children[i]];
        if (c.count == 0 && HalfArea(c) > widest_area) {
          widest_area = HalfArea(c);
          widest = i;
        }
      }
      if (widest < 0) break;
      const std::uint32_t opened = children[widest];
      children[widest] = opened + 1;
      children[count++] = binary[opened].index;
    }
  }
  Node node{};
  for (int i = 0; i < W; ++i) {
    for (int k = 0; k < 3; ++k) {
      node.bounds[k][i] = std::numeric_limits<float>::infinity();
      node.bounds[3 + k][i] = -std::numeric_limits<float>::infinity();
    }
  }
  node.count = static_cast<std::uint32_t>(count);
  for (int i = 0; i < count; ++i) {
    const BvhNode& c = binary[children[i]];
    for (int k = 0; k < 3; ++k) {
      node.bounds[k][i] = c.lo[k];
      node.bounds[3 + k][i] = c.hi[k];
    }
    if (c.count > 0) {
      node.child[i] = kBvh4Leaf | c.index;
    } else {
      node.child[i] = static_cast<std::uint32_t>(out.size());
      Collapse<W>(binary, children[i], out);
    }
  }
  out[self] = node;
}

template <int W, class Node>
LargeVector<Node> CollapseTo(const LargeVector<BvhNode>& binary) {
  LargeVector<Node> nodes;
  if (binary.empty()) return nodes;
  // Each wide node but a one-leaf root has its own binary interior node at its top, so this
  // bounds the count. As with the binary build, the untouched part of the reservation costs
  // address space only (about a third of it is used with 4 children), and nothing is copied.
  const std::size_t interior = (binary.size() - 1) / 2;
  nodes.reserve(interior + 1);
  Collapse<W>(binary, 0, nodes);
  return nodes;
}

}  // namespace

LargeVector<Bvh4Node> CollapseToBvh4(const LargeVector<BvhNode>& binary) {
  return CollapseTo<4, Bvh4Node>(binary);
}

LargeVector<Bvh8Node> CollapseToBvh8(const LargeVector<BvhNode>& binary) {
  return CollapseTo<8, Bvh8Node>(binary);
}

}  // namespace lancer::accel
