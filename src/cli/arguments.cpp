#include "cli/arguments.h"

#include <charconv>
#include <cmath>

namespace lancer::cli {

bool Arguments::Flag(const std::string& name) {
  if (Done() || Peek() != name) return false;
  ++index_;
  return true;
}

bool Arguments::Option(const std::string& name, std::string* value) {
  if (Done()) return false;
  const std::string& argument = Peek();
  if (argument == name) {
    ++index_;
    if (Done()) {
      Fail(name + " needs a value");
      *value = "";
      return true;
    }
    *value = arguments_[index_++];
    return true;
  }
  if (argument.size() > name.size() && argument.compare(0, name.size(), name) == 0 &&
      argument[name.size()] == '=') {
    *value = argument.substr(name.size() + 1);
    ++index_;
    return true;
  }
  return false;
}

std::int64_t Arguments::Integer(const std::string& name, const std::string& text, std::int64_t min,
                                std::int64_t max) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) {
    Fail(name + " needs a whole number, found '" + text + "'");
    return min;
  }
  if (value < min || value > max) {
    Fail(name + " must be between " + std::to_string(min) + " and " + std::to_string(max) +
         ", found " + text);
    return min;
  }
  return value;
}

double Arguments::Number(const std::string& name, const std::string& text) {
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty() ||
      !std::isfinite(value)) {
    Fail(name + " needs a number, found '" + text + "'");
    return 0;
  }
  return value;
}

bool Arguments::AnimationOption(AnimationOptions& options) {
  std::string value;
  if (Option("--clock", &value)) {
    options.clock = Number("--clock", value);
  } else if (Option("--frames", &value)) {
    options.frames = Integer("--frames", value, 1, 10'000'000);
  } else if (Option("--frame", &value)) {
    options.frame = Integer("--frame", value, 0, 10'000'000);
  } else if (Flag("--resume")) {
    options.resume = true;
  } else if (Option("--video", &value)) {
    options.video = value;
    if (value.empty()) Fail("--video needs a file name");
  } else if (Option("--fps", &value)) {
    options.fps = Integer("--fps", value, 1, 1000);
  } else {
    return false;
  }
  return true;
}

bool Arguments::FrontEndOption(FrontEndOptions& options) {
  std::string value;
  constexpr std::int64_t kHuge = std::int64_t{1} << 62;
  if (Option("--max-nesting", &value)) {
    options.limits.max_nesting =
        static_cast<std::size_t>(Integer("--max-nesting", value, 1, 1'000'000));
  } else if (Option("--max-recursion", &value)) {
    options.limits.max_recursion_depth =
        static_cast<std::size_t>(Integer("--max-recursion", value, 1, 100'000'000));
  } else if (Option("--max-steps", &value)) {
    options.limits.max_steps = static_cast<std::uint64_t>(Integer("--max-steps", value, 1, kHuge));
  } else if (Option("--max-objects", &value)) {
    options.limits.max_objects =
        static_cast<std::uint64_t>(Integer("--max-objects", value, 0, kHuge));
  } else if (Option("--max-identifier-length", &value)) {
    options.limits.max_identifier_length =
        static_cast<std::size_t>(Integer("--max-identifier-length", value, 1, 1 << 30));
  } else if (Option("--max-file-bytes", &value)) {
    options.limits.max_file_bytes =
        static_cast<std::size_t>(Integer("--max-file-bytes", value, 0, 0xFFFFFFFEll));
  } else if (Option("-I", &value) || Option("--include-dir", &value)) {
    options.load.include_folders.push_back(value);
  } else if (Peek().size() > 2 && Peek().compare(0, 2, "-I") == 0) {
    options.load.include_folders.push_back(Take().substr(2));
  } else if (Option("--set", &value)) {
    const std::size_t equals = value.find('=');
    if (equals == std::string::npos || equals == 0)
      Fail("--set takes NAME=VALUE, found '" + value + "'");
    else
      options.load.overrides.emplace_back(value.substr(0, equals), value.substr(equals + 1));
  } else if (Option("--color", &value)) {
    if (value == "auto")
      options.color = lang::ColorMode::Auto;
    else if (value == "always")
      options.color = lang::ColorMode::Always;
    else if (value == "never")
      options.color = lang::ColorMode::Never;
    else
      Fail("--color takes 'auto', 'always' or 'never', found '" + value + "'");
  } else if (Option("--warnings", &value)) {
    if (value == "error")
      options.warnings_as_errors = true;
    else if (value == "warn")
      options.warnings_as_errors = false;
    else
      Fail("--warnings takes 'warn' or 'error', found '" + value + "'");
  } else if (Option("--format", &value)) {
    if (value == "json")
      options.json = true;
    else if (value == "text")
      options.json = false;
    else
      Fail("--format takes 'text' or 'json', found '" + value + "'");
  } else {
    return false;
  }
  return true;
}

}  // namespace lancer::cli
