#pragma once

namespace lancer::serve {

// The preview page and its script, built into the binary: the page needs nothing from the
// network (no fonts, styles or scripts from elsewhere) and works offline.
extern const char* const kWatchPage;
extern const char* const kWatchScript;

}  // namespace lancer::serve
