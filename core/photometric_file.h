// Photometric files: IES LM-63 (written as LM-63-2002) and EULUMDAT (.ldt), type C, read and
// written as one table of absolute intensities (cd) over C-planes and gamma angles.
//
// Writing (the far-field detector's ID.ies and ID.ldt):
//   IES     TILT=NONE, absolute photometry (1 lamp of -1 lumens, multiplier 1), photometric
//           type C (1), metres, a point opening (0 x 0 x 0); horizontal angles 0 ... 360 (C0
//           repeated as 360 when the table holds several planes: the standard's "no lateral
//           symmetry"), one plane 0 for a rotationally symmetric table; ten numbers a line.
//   EULUMDAT symmetry 0 (1 for a single plane), Mc planes 0, dC, ..., 360 - dC, Ng gamma
//           angles (Dg = 0: not equidistant), intensities in cd/klm of the lamp flux recorded
//           in the lamp set (so cd = value x flux / 1000), LOR and downward flux fraction as
//           given; direct ratios 0 (not computed).
//   Numbers in fixed notation (no exponents, which some readers reject) with about seven
//   significant digits of the table's largest value.
// Reading: LM-63-1995/2002/2019 and undated files, TILT=NONE or TILT=INCLUDE (the lamp's
// multiplying factor at tilt 0, the orientation it was photometered in, is applied; a separate
// TILT=<file> is refused); type C only (types A and B are refused naming the field). The
// horizontal angles say the symmetry: one angle 0 (rotational), 0-90 (quadrant), 0-180
// (bilateral about C0-C180), 90-270 (bilateral about C90-C270), 0 to more than 180 (none; a
// last angle below 360 wraps to C0). EULUMDAT Isym 0-4: none, rotational, C0-C180 (planes
// C0-C180 stored), C90-C270 (planes C270 ... C0 ... C90 stored: Mc1 = 3 Mc / 4 + 1, Mc2 =
// Mc1 + Mc / 2, held here as the mirrored planes C90-C270), both (C0-C90). cd = IES values x
// multiplier x ballast factor x tilt factor (the same for absolute photometry, lumens -1, and
// relative: the values are the luminaire's candela with its rated lamps); EULUMDAT values
// (cd/klm) x total lamp flux / 1000 x conversion factor (a negative lamp count, absolute
// photometry, makes that flux the luminaire's). The luminous opening: IES width/length (feet
// or metres per the units flag; both negative: round, diameter |length|; LM-63-2002's
// meaning), EULUMDAT lines 16/17 (mm; width 0: round). Errors name the file, line and field.
// expand_symmetry() turns any table into the full one, C-planes 0 ... 360 inclusive.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace lg {

struct photometric_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Which C-planes a table holds and how the others follow (type C photometry).
enum class c_symmetry {
  none,           // c_deg from 0 to at most 360 (all planes; below 360 wraps to C0)
  rotational,     // one plane (c_deg {0}) for all
  quadrant,       // c_deg 0 ... 90; I(C) = I(180 - C) = I(180 + C) = I(360 - C)
  bilateral_c0,   // c_deg 0 ... 180; I(C) = I(360 - C)
  bilateral_c90,  // c_deg 90 ... 270; I(C) = I(180 - C)
};
const char* to_string(c_symmetry s);

// The luminous opening the file gives, in mm: width along C90-C270, length along C0-C180.
struct luminous_opening {
  enum shape_kind { point, rect, disc, other } shape = point;  // other: not a flat rect or disc
  double width_mm = 0.0, length_mm = 0.0;                       // disc: both the diameter
  std::string description;                                      // what the file said, for messages
  int line = 0;                                                 // where the file gives it
};

struct photometric_table {
  c_symmetry symmetry = c_symmetry::none;
  std::vector<double> c_deg;      // C-planes, ascending (the symmetry's range)
  std::vector<double> gamma_deg;  // gamma angles, ascending from 0
  std::vector<double> candela;    // [c * gamma_deg.size() + g]
  double lamp_flux_lm = -1.0;     // IES lumens per lamp (-1: absolute); EULUMDAT lamp flux
  double lor_percent = 100.0;     // EULUMDAT light output ratio
  double downward_percent = 0.0;  // EULUMDAT downward flux fraction
  std::string luminaire;          // IES [LUMINAIRE], EULUMDAT luminaire name
  std::string test;               // IES [TEST], EULUMDAT measurement report
  bool absolute = false;          // IES lumens -1, EULUMDAT negative lamp count (read only)
  luminous_opening opening;       // read only

  double at(size_t c, size_t g) const { return candela[c * gamma_deg.size() + g]; }
};

std::string write_ies(const photometric_table& t);
// t.lamp_flux_lm must be > 0 (EULUMDAT intensities are relative to it).
std::string write_ldt(const photometric_table& t);
photometric_table read_ies(const std::string& text, const std::string& file);
photometric_table read_ldt(const std::string& text, const std::string& file);
// By extension: .ldt (any case) is EULUMDAT, anything else IES LM-63.
photometric_table read_photometric(const std::string& text, const std::string& file);

// The same distribution with every C-plane written out: symmetry none, c_deg from 0 to 360
// inclusive (360 a copy of C0), including every mirror image of a stored plane, so that
// interpolating linearly between neighbouring planes equals interpolating the stored planes at
// the mirrored angle.
photometric_table expand_symmetry(const photometric_table& t);

}  // namespace lg
