#pragma once

#include <functional>
#include <string>
#include <vector>

#include "lang/diagnostic.h"
#include "lang/limits.h"
#include "lang/load_scene.h"
#include "lang/source.h"
#include "render/renderer.h"

namespace lancer::dist {

// One image to render: frame `index` of the animation (0 for a still), at time `clock`.
struct Frame {
  int index = 0;
  double clock = 0;
  std::string path;  // the image file to write
};

// A render: a still (one frame) or some frames of an animation.
struct Job {
  std::string scene_path;
  lang::Limits limits;
  lang::LoadOptions load;           // -I folders, --set parameters (its clock is the frame's)
  bool warnings_as_errors = false;  // --warnings=error
  render::RenderOptions render;
  std::vector<Frame> frames;  // in order
  bool animation = false;     // --frames: messages name the frames
  int frame_count = 1;        // frames of the whole animation
  std::string pattern;        // the animation's output pattern (for the video)
  bool resume = false;        // skip the frames whose file already holds a complete image
  std::string video;          // "" for none: else assemble frames 0 .. frame_count-1 into it
  int fps = 24;
  bool quiet = false;
  // Shows the diagnostics of a load to the user (text or JSON, as asked). Called on rank 0 only.
  std::function<void(const lang::LoadResult&)> show_diagnostics;
  // Progress of the whole job in [0, 1] (may be empty), on rank 0.
  std::function<void(double)> progress;
};

enum class Outcome {
  kOk,
  kSceneError,  // the scene has errors (at some frame's clock): shown once, on rank 0
  kFailed,      // unreadable scene, unwritable output, ffmpeg missing or failing: said on rank 0
  kLostRank,    // a rank stopped answering: the frames written are complete, the rest is not
};

// Runs the job, on this process or, when it was started by mpirun (or srun) with several
// ranks and MPI is built in, on all of them: rank 0 hands out frames and tiles, gathers the
// pixels and writes every file; the images are the same bytes either way. Messages go to
// stderr and the summary to stdout, from rank 0 only.
Outcome RunJob(const Job& job);

}  // namespace lancer::dist
