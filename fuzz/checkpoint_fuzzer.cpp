// libFuzzer target: bytes -> a checkpoint, as `run --resume` reads it. The first byte picks
// what the rest is:
//   even: a whole checkpoint file -> parse_checkpoint (magic, checksum line, length, body);
//   odd:  a solver state, wrapped in a valid file (so the checksum does not stop every input)
//         -> parse_checkpoint -> restore into the integrator of method (byte / 2) % 4 of a
//         small fixed scene -> one short run from there.
// A clean rejection is a checkpoint_error; anything else (another exception, a sanitizer
// report, a hang, a huge allocation) is a finding. The seeds in corpus/checkpoint/ are real
// states of this scene (scripts/make-checkpoint-seeds.sh writes them).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "cli/checkpoint_file.h"
#include "core/checkpoint.h"
#include "core/integrator.h"
#include "lightguide/design.h"

namespace {

const char* const methods[4] = {"forward", "sppm", "auto", "path"};

// The scenes the seeds were written for: fuzz/checkpoint_specs/METHOD.json.
const lg::design& scene_for(int method) {
  static std::unique_ptr<lg::design> designs[4];
  if (!designs[method])
    designs[method] = std::make_unique<lg::design>(lg::load_design(
        std::string(LIGHTGUIDE_FUZZ_CHECKPOINT_SPECS) + "/" + methods[method] + ".json"));
  return *designs[method];
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] % 2 == 0) {
      lg::parse_checkpoint(rest, "fuzz.lgck");
      return 0;
    }
    const int method = (data[0] / 2) % 4;
    const lg::checkpoint_file c =
        lg::parse_checkpoint(lg::checkpoint_bytes({{{"fuzz", true}}, rest}), "fuzz.lgck");
    const lg::design& d = scene_for(method);
    auto solver = lg::make_integrator(*d.scn, d.solver);
    solver->restore(c.state);
    std::atomic<bool> cancel{false};
    lg::run_control control;
    control.cancel = &cancel;
    int passes = 0;
    control.progress = [&](const lg::progress_info&) {
      if (++passes >= 2) cancel.store(true);  // a short run: restore is what is fuzzed
    };
    solver->run(control);
  } catch (const lg::checkpoint_error&) {
  }
  return 0;
}
