#include "accel/bvh.h"

#include <algorithm>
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

struct PrimRef {
  Aabb box;
  std::uint32_t index;
  float Centroid(int axis) const { return box.lo[axis] + box.hi[axis]; }
};

void Grow(Aabb& a, const Aabb& b) {
  for (int k = 0; k < 3; ++k) {
    a.lo[k] = std::min(a.lo[k], b.lo[k]);
    a.hi[k] = std::max(a.hi[k], b.hi[k]);
  }
}

float HalfArea(const Aabb& a) {
  const float dx = a.hi[0] - a.lo[0], dy = a.hi[1] - a.lo[1], dz = a.hi[2] - a.lo[2];
  return dx < 0 ? 0 : dx * dy + dy * dz + dz * dx;
}

// Bounds of the primitives and of their centroids (as lo + hi, twice the centre).
struct RangeInfo {
  Aabb bounds;
  Aabb centroids;
};

RangeInfo Measure(const PrimRef* refs, std::size_t count) {
  RangeInfo info;
  for (std::size_t i = 0; i < count; ++i) {
    Grow(info.bounds, refs[i].box);
    for (int k = 0; k < 3; ++k) {
      const float c = refs[i].Centroid(k);
      info.centroids.lo[k] = std::min(info.centroids.lo[k], c);
      info.centroids.hi[k] = std::max(info.centroids.hi[k], c);
    }
  }
  return info;
}

struct Split {
  std::size_t middle = 0;  // number of primitives going left; 0 = make a leaf
  int axis = 0;
  RangeInfo left, right;
};

struct Bin {
  RangeInfo info;
  std::uint32_t count = 0;
};

void AddToBin(Bin& bin, const PrimRef& ref) {
  Grow(bin.info.bounds, ref.box);
  for (int k = 0; k < 3; ++k) {
    const float c = ref.Centroid(k);
    bin.info.centroids.lo[k] = std::min(bin.info.centroids.lo[k], c);
    bin.info.centroids.hi[k] = std::max(bin.info.centroids.hi[k], c);
  }
  ++bin.count;
}

void Merge(RangeInfo& a, const RangeInfo& b) {
  Grow(a.bounds, b.bounds);
  Grow(a.centroids, b.centroids);
}

// Chooses how to split refs[0, count): binned SAH, or a median split when the SAH cannot
// separate the centroids or the tree is getting too deep. middle == 0 means "make a leaf".
Split ChooseSplit(PrimRef* refs, std::size_t count, const RangeInfo& info, int depth,
                  int max_leaf_size) {
  Split split;
  if (count <= 1) return split;
  int widest = 0;
  float widest_extent = -1;
  for (int k = 0; k < 3; ++k) {
    const float extent = info.centroids.hi[k] - info.centroids.lo[k];
    if (extent > widest_extent) {
      widest_extent = extent;
      widest = k;
    }
  }
  bool median = depth >= kSahDepthLimit;
  if (!median && widest_extent > 0) {
    Bin bins[3][kBins];
    float scale[3];
    for (int k = 0; k < 3; ++k) {
      const float extent = info.centroids.hi[k] - info.centroids.lo[k];
      scale[k] = extent > 0 ? kBins * (1 - 1e-6f) / extent : 0;
    }
    for (std::size_t i = 0; i < count; ++i) {
      for (int k = 0; k < 3; ++k) {
        int b = static_cast<int>((refs[i].Centroid(k) - info.centroids.lo[k]) * scale[k]);
        b = std::clamp(b, 0, kBins - 1);
        AddToBin(bins[k][b], refs[i]);
      }
    }
    float best_cost = std::numeric_limits<float>::infinity();
    int best_axis = -1, best_bin = 0;
    for (int k = 0; k < 3; ++k) {
      if (scale[k] == 0) continue;
      // Sweep from the right, then from the left, costing each of the kBins - 1 planes.
      float right_cost[kBins];
      Aabb right_bounds;
      std::uint32_t right_count = 0;
      for (int b = kBins - 1; b > 0; --b) {
        Grow(right_bounds, bins[k][b].info.bounds);
        right_count += bins[k][b].count;
        right_cost[b] = HalfArea(right_bounds) * right_count;
      }
      Aabb left_bounds;
      std::uint32_t left_count = 0;
      for (int b = 0; b < kBins - 1; ++b) {
        Grow(left_bounds, bins[k][b].info.bounds);
        left_count += bins[k][b].count;
        if (left_count == 0 || left_count == count) continue;
        const float cost = HalfArea(left_bounds) * left_count + right_cost[b + 1];
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = k;
          best_bin = b;
        }
      }
    }
    if (best_axis >= 0) {
      const float area = HalfArea(info.bounds);
      const float split_cost = kTraversalCost + (area > 0 ? best_cost / area : count);
      if (count <= static_cast<std::size_t>(max_leaf_size) && split_cost >= count) return split;
      const int k = best_axis;
      PrimRef* middle = std::partition(refs, refs + count, [&](const PrimRef& ref) {
        const int b =
            std::clamp(static_cast<int>((ref.Centroid(k) - info.centroids.lo[k]) * scale[k]), 0,
                       kBins - 1);
        return b <= best_bin;
      });
      split.middle = static_cast<std::size_t>(middle - refs);
      split.axis = k;
      for (int b = 0; b < kBins; ++b) {
        if (bins[k][b].count == 0) continue;
        Merge(b <= best_bin ? split.left : split.right, bins[k][b].info);
      }
      return split;
    }
    median = true;
  }
  if (count <= static_cast<std::size_t>(max_leaf_size)) return split;
  // Identical centroids or too deep: split by position along the widest axis.
  split.middle = count / 2;
  split.axis = widest;
  std::nth_element(refs, refs + split.middle, refs + count,
                   [widest](const PrimRef& a, const PrimRef& b) {
                     return a.Centroid(widest) < b.Centroid(widest);
                   });
  split.left = Measure(refs, split.middle);
  split.right = Measure(refs + split.middle, count - split.middle);
  return split;
}

class Builder {
 public:
  Builder(PrimRef* refs, int max_leaf_size) : refs_(refs), max_leaf_size_(max_leaf_size) {}

  // Appends the subtree of refs[begin, end) to `nodes` in depth-first order. Interior nodes'
  // `index` is relative to nodes' start. Spawns threads while parallel_depth > 0.
  void Build(std::size_t begin, std::size_t end, const RangeInfo& info, int depth,
             int parallel_depth, std::vector<BvhNode>& nodes) const {
    const std::size_t self = nodes.size();
    nodes.emplace_back();
    BvhNode node{};
    for (int k = 0; k < 3; ++k) {
      node.lo[k] = info.bounds.lo[k];
      node.hi[k] = info.bounds.hi[k];
    }
    const Split split = ChooseSplit(refs_ + begin, end - begin, info, depth, max_leaf_size_);
    if (split.middle == 0) {
      node.index = static_cast<std::uint32_t>(begin);
      node.count = static_cast<std::uint16_t>(end - begin);
      nodes[self] = node;
      return;
    }
    const std::size_t middle = begin + split.middle;
    node.axis = static_cast<std::uint8_t>(split.axis);
    if (parallel_depth > 0 && end - begin >= kParallelThreshold) {
      std::vector<BvhNode> second_nodes;
      std::thread second_thread([&] {
        Build(middle, end, split.right, depth + 1, parallel_depth - 1, second_nodes);
      });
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
    // Children appended by the recursion were numbered from nodes' start, as was `self`.
  }

 private:
  PrimRef* refs_;
  int max_leaf_size_;
};

}  // namespace

Bvh Bvh::Build(std::span<const Aabb> bounds, const BuildOptions& options) {
  Bvh bvh;
  if (bounds.empty()) return bvh;
  std::vector<PrimRef> refs(bounds.size());
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    refs[i].box = bounds[i];
    refs[i].index = static_cast<std::uint32_t>(i);
  }
  const int threads = options.threads > 0 ? options.threads : HardwareThreads();
  int parallel_depth = 0;
  // One level more than log2(threads), so that uneven splits still keep every core busy.
  while ((1 << parallel_depth) < threads) ++parallel_depth;
  if (threads > 1) ++parallel_depth;
  const int max_leaf_size = std::clamp(options.max_leaf_size, 1, 255);
  const RangeInfo info = Measure(refs.data(), refs.size());
  bvh.nodes_.reserve(2 * refs.size() / std::max(1, max_leaf_size / 2));
  Builder(refs.data(), max_leaf_size).Build(0, refs.size(), info, 0, parallel_depth, bvh.nodes_);
  bvh.nodes_.shrink_to_fit();
  bvh.order_.resize(refs.size());
  for (std::size_t i = 0; i < refs.size(); ++i) bvh.order_[i] = refs[i].index;
  return bvh;
}

}  // namespace lancer::accel
