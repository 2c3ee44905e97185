#include "cli/variant_check.h"

#include <filesystem>

#include "cli/run_command.h"
#include "core/input_file.h"

namespace lg {

std::vector<json> check_variants(const design& d, std::optional<uint64_t> photons) {
  std::string text;
  try {
    text = read_input_file(d.file, max_spec_bytes, "a spec file");
  } catch (const input_file_error& e) {
    throw spec_error(e.what());
  }
  const json raw = parse_spec_text(text, d.file);
  std::string base_dir = std::filesystem::path(d.file).parent_path().string();
  if (base_dir.empty()) base_dir = ".";

  std::vector<json> specs;
  std::vector<std::string> errors;
  for (const variant& v : d.variants) {
    specs.push_back(apply_variant(raw, v));
    if (v.set.empty() && !photons) continue;  // the base: d itself
    try {
      design vd = load_design_from_text(specs.back().dump(), d.file, base_dir);
      if (photons) apply_photon_option(vd, *photons);
    } catch (const spec_error& e) {
      std::string values;
      for (const auto& [ptr, value] : v.set) values += (values.empty() ? "" : "; ") + ptr + "=" + value.dump();
      errors.push_back("variant '" + v.name + "' (" + values + "): " + e.what());
    }
  }
  if (errors.size() == 1) throw spec_error(errors[0]);
  if (!errors.empty()) {
    // A sweep can make thousands of bad points: the first few say enough.
    std::string msg = std::to_string(errors.size()) + " of " + std::to_string(d.variants.size()) +
                      " variants are not valid specs:";
    for (size_t i = 0; i < errors.size() && i < 10; ++i) msg += "\n  " + errors[i];
    if (errors.size() > 10) msg += "\n  ... and " + std::to_string(errors.size() - 10) + " more";
    throw spec_error(msg);
  }
  return specs;
}

}  // namespace lg
