#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "render/renderer.h"

namespace lancer::render {

// Writes PNG (EncodePng: 8-bit RGB, no colour-space chunk) or binary PPM (P6) chosen by the
// extension of path (.png/.ppm, case-insensitive); any other extension is an error. Atomic: writes
// a temporary file in the same folder, fsyncs, then renames over path; on any failure removes the
// temporary and leaves an existing file at path untouched. Returns an error message ("cannot write
// 'out.png': Permission denied") or std::nullopt. Calls from several threads are serialised.
std::optional<std::string> WriteImage(const std::string& path, const Image& image);

// Writes `contents` to `path` as atomically as WriteImage (`lancer fmt -i`): the old file
// stays whole until the new one replaces it, and the new one has the permission bits `mode`
// from the start. Returns an error message or std::nullopt.
std::optional<std::string> WriteFileAtomically(const std::string& path, std::string_view contents,
                                               unsigned mode = 0644);

// Async-signal-safe: removes the temporary file of a write in progress, if any (the CLI's
// SIGINT/SIGTERM handler calls it before re-raising).
void RemoveTemporaryOnSignal();

// For tests: the paths of WriteImage that a given machine may never take.
struct WriteTesting {
  // false: behave as on a file system without unnamed files (O_TMPFILE), which writes a named
  // temporary (mkstemp) and renames it.
  bool unnamed_files = true;
  // Called while a named temporary exists (its name is taken, the image not yet renamed over
  // the target), as a signal could arrive then.
  void (*while_temporary_exists)() = nullptr;
  // false: PNGs compressed as before the run-length strategy (zlib level 3, its default
  // strategy), the baseline of the writing benchmark.
  bool png_run_length = true;
};
// Sets how later WriteImage calls behave; returns the previous setting.
WriteTesting SetWriteTesting(const WriteTesting& testing);

// Reads a PNG (any colour type, as 8-bit RGB: the stored values, no gamma conversion) or a
// PPM (P6, maxval 255, comments allowed), chosen by the file's contents. On failure returns
// std::nullopt and, when error is not null, sets *error ("cannot read 'a.png': ...").
std::optional<Image> ReadImage(const std::string& path, std::string* error);

}  // namespace lancer::render
