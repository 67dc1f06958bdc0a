#pragma once

#include <string>

#include "scene/scene.h"

// The evaluated scene as canonical text (`lancer check --dump`, the valid scene tests): one
// line per item, doubles as %.17g so that equal text means equal bits. The format is
// documented in docs/language.md, section "The scene dump".
namespace lancer::scene {

// "ambient …", "camera …", then one line per light, sphere, plane and box, in that order and,
// within a kind, in the order they were put; each line ends with '\n'.
std::string DumpScene(const Scene& scene);

// "1 object, 2 lights": the counts `lancer check` reports, singular or plural.
std::string SceneSummary(const Scene& scene);

}  // namespace lancer::scene
