// The viridis colour map (perceptually uniform, readable in greyscale and by most colour-blind
// readers) as matplotlib's 256-entry table, rounded to 8-bit sRGB, for the report heatmaps
// and the PNG maps alike, so a colour means the same value in both.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace lg {

using rgb8 = std::array<uint8_t, 3>;

// Entry k of the 256-entry table (k clamped to [0, 255]).
rgb8 viridis_entry(int k);
// The entry for t in [0, 1] (clamped; NaN gives entry 0): entry floor(t * 256), 255 at t = 1,
// so each entry covers an equal 1/256 of the scale.
rgb8 viridis(double t);
// viridis(t) as "#rrggbb".
std::string viridis_hex(double t);

}  // namespace lg
