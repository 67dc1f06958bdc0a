#pragma once

#include <optional>
#include <string>

namespace lancer::dist {

// The clock of frame `index` of an animation of `count` frames: index / (count - 1), so that
// the first frame is at 0 and the last at 1; 0 when there is one frame.
double FrameClock(int index, int count);

// True when `pattern` holds a '%' conversion (well formed or not).
bool HasFrameNumber(const std::string& pattern);

// Checks an animation's output pattern: exactly one frame number, written %d or %0Nd
// (N from 1 to 9, such as %04d), '%%' for a percent sign. Returns an error message
// ("-o 'out/%f.png': ...") or std::nullopt.
std::optional<std::string> CheckFramePattern(const std::string& pattern);

// The pattern (checked) with the frame number in place of its conversion.
std::string FramePath(const std::string& pattern, int index);

// Creates the folders above `path` that do not exist yet (as mkdir -p). Returns an error
// message ("cannot create folder 'out': Permission denied") or std::nullopt.
std::optional<std::string> CreateFolders(const std::string& path);

}  // namespace lancer::dist
