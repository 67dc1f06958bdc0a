#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cli/cli.h"

namespace lancer::cli {

// The options of animations and of resumed renders (see RenderCommand).
struct AnimationOptions {
  std::optional<double> clock;        // --clock X
  std::int64_t frames = 0;            // --frames N; 0: a still
  std::optional<std::int64_t> frame;  // --frame K: only that frame of the N
  bool resume = false;                // --resume
  std::string video;                  // --video FILE
  std::int64_t fps = 24;              // --fps N
  // True when an option was given that only the frame loop (dist/) handles.
  bool NeedsFrameLoop() const { return frames > 0 || resume || !video.empty(); }
};

// A small command-line scanner: `--name=value`, `--name value` and `-o value` forms.
class Arguments {
 public:
  explicit Arguments(const std::vector<std::string>& arguments) : arguments_(arguments) {}

  bool Done() const { return index_ >= arguments_.size(); }
  const std::string& Peek() const { return arguments_[index_]; }
  // True when the next argument is the option `name`; its value (if it takes one) is stored.
  bool Option(const std::string& name, std::string* value);
  bool Flag(const std::string& name);
  std::string Take() { return arguments_[index_++]; }
  // The first problem met ("--width needs a value"), if any.
  const std::string& error() const { return error_; }
  void Fail(std::string message) {
    if (error_.empty()) error_ = std::move(message);
  }

  // Parses an integer option value within [min, max]; records an error otherwise.
  std::int64_t Integer(const std::string& name, const std::string& text, std::int64_t min,
                       std::int64_t max);
  // Parses a finite decimal number option value; records an error otherwise.
  double Number(const std::string& name, const std::string& text);
  // Consumes an animation option (--clock, --frames, --frame, --resume, --video, --fps);
  // true if it was one.
  bool AnimationOption(AnimationOptions& options);
  // Consumes a limit option common to the front end (--max-steps …); true if it was one.
  bool FrontEndOption(FrontEndOptions& options);

 private:
  const std::vector<std::string>& arguments_;
  std::size_t index_ = 0;
  std::string error_;
};

}  // namespace lancer::cli
