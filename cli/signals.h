// SIGINT/SIGTERM for every command. While a command is still loading (spec, meshes,
// generators, acceleration structure: nothing written yet) a signal ends the process at once
// with exit 130. Once it works on results, a signal sets interrupted() and the solver stops at
// the next photon chunk or pass, so what was computed is written; a second signal ends the
// process at once. SIGXFSZ is ignored so a file-size limit is a write error, not a kill.
#pragma once

#include <atomic>

namespace lg {

void install_signal_handlers();
std::atomic<bool>& interrupted();
// loading(true): a signal exits at once; loading(false): it sets interrupted().
void set_loading(bool on);

}  // namespace lg
