#pragma once

#include <optional>
#include <string>

namespace lancer::dist {

// The full path of `program` found in the folders of $PATH, or "" when it is not there.
std::string FindProgram(const std::string& program);

// The message for a missing ffmpeg, given before any frame is rendered.
std::string NoFfmpegMessage(const std::string& video);

// Assembles frames 0 .. count-1 of `pattern` (a checked frame pattern) into `video` with the
// ffmpeg command at `ffmpeg`, `fps` frames per second; the container and codec follow the
// extension (.mp4: H.264, yuv420p, odd sizes padded to even). Atomic like the images: ffmpeg
// writes a temporary in the same folder, renamed over `video` when it succeeds. Returns an
// error message or std::nullopt.
std::optional<std::string> AssembleVideo(const std::string& ffmpeg, const std::string& pattern,
                                         int count, int fps, const std::string& video);

}  // namespace lancer::dist
