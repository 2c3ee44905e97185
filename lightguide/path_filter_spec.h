// Path filters by name (core/path_filter.h), for `lightguide rays` and a detector's
// path_filter block:
//   hit          names the path must have met; "!NAME": never met. A name is a surface
//                "GEOMETRY_ID/ROLE", or a geometry id for any of its roles.
//   fate         detected | absorbed | escaped | returned | terminated
//   min_bounces  at least this many surface interactions
//   last         the surface the light met last before it left (for escaped or returned
//                light: where it left), a name as for hit, or "none" (it met none)
//   detector     {"id": ID, "cells": [x0, x1, y0, y1]}: reached those cells (inclusive, 0-based
//                column x and row y; cells optional: any) of that detector's front
// Unknown names are errors listing the valid ones.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/path_filter.h"
#include "core/scene.h"

namespace lg {

struct path_filter_error : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Surface ids a name stands for (throws path_filter_error naming the valid ones).
std::vector<int> surfaces_named(const scene& s, const std::string& name);
void add_hit(path_filter& f, const scene& s, const std::string& name);  // "!" prefix: never
void set_fate(path_filter& f, const std::string& fate);
void add_last(path_filter& f, const scene& s, const std::string& name);
// "x0:x1,y0:y1" (cells, inclusive) for detector `id`.
void set_detector(path_filter& f, const scene& s, const std::string& id, const std::string& cells);
void set_detector_cells(path_filter& f, const irradiance_detector& d, int x0, int x1, int y0, int y1);
// A readable account of the filter, for messages and the rays command's counts.
std::string describe(const path_filter& f, const scene& s);

}  // namespace lg
