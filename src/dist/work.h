#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "lang/limits.h"
#include "lang/load_scene.h"
#include "render/renderer.h"

namespace lancer::dist {

// A piece of work: one rectangle (the whole image, or a tile) of one frame of the job.
struct Unit {
  int id = 0;
  int frame = 0;  // position in Job::frames
  render::PixelRect rect;
};

// Cuts `frames` frames of width x height into units, frame after frame, for `workers` ranks:
// whole frames when there are at least two per worker, else square tiles small enough that
// each worker gets about eight (one frame alone is a single unit when workers is 1).
std::vector<Unit> CutIntoUnits(int frames, int width, int height, int workers);

// Rank 0's bookkeeping: hands the units out in order and assembles each frame from the
// pixels of its units. Thread-safe.
class WorkQueue {
 public:
  WorkQueue(std::vector<Unit> units, int frames, int width, int height);

  // The next unit to render, or nothing when all were handed out (or after Stop).
  std::optional<Unit> Take();
  // Stores the pixels (unit.rect.bytes()) of a rendered unit; when it was the last of its
  // frame, returns that frame's image (and forgets it).
  std::optional<render::Image> Finish(const Unit& unit, const std::uint8_t* pixels);
  // Hands out nothing more.
  void Stop();
  int units() const { return static_cast<int>(units_.size()); }
  // How many units are still to be handed out.
  int remaining() const;
  // The unit of that id (0 <= id < units()).
  const Unit& unit(int id) const { return units_[id]; }
  int finished() const;

 private:
  struct FrameState {
    render::Image image;
    int missing = 0;  // units not yet finished
  };

  mutable std::mutex mutex_;
  std::vector<Unit> units_;
  std::size_t next_ = 0;
  int finished_ = 0;
  int width_, height_;
  std::vector<FrameState> frames_;
};

// A worker's current frame: loads the scene at a frame's clock (from the source text every
// rank holds) when a unit of another frame comes, and renders units of it.
class FrameCache {
 public:
  FrameCache(const lang::SourceFile& source, const lang::Limits& limits,
             const lang::LoadOptions& load, const render::RenderOptions& options,
             bool warnings_as_errors);
  ~FrameCache();

  // Makes `frame` (at `clock`) the current one; false when the scene has errors at that
  // clock (loaded() says which). The last load's warnings stay in loaded() too.
  bool Prepare(int frame, double clock);
  // Renders a rectangle of the current frame into pixels (rect.bytes()); returns the rays.
  std::uint64_t Render(const render::PixelRect& rect, std::uint8_t* pixels,
                       const std::function<void(double)>& progress) const;
  // The last load's diagnostics and files (its scene moved into the renderer).
  const lang::LoadResult& loaded() const { return loaded_; }

 private:
  const lang::SourceFile& source_;
  const lang::Limits& limits_;
  lang::LoadOptions load_;
  const render::RenderOptions& options_;
  bool warnings_as_errors_;
  int frame_ = -1;
  std::optional<scene::Scene> scene_;
  std::unique_ptr<render::FrameRenderer> renderer_;
  lang::LoadResult loaded_;
};

}  // namespace lancer::dist
