#include "cli/signals.h"

#include <unistd.h>

#include <csignal>

namespace lg {

namespace {

std::atomic<bool> interrupted_flag{false};
std::atomic<bool> loading_flag{false};
static_assert(std::atomic<bool>::is_always_lock_free, "used from a signal handler");

extern "C" void on_signal(int sig) {
  if (loading_flag.load()) {
    // Only async-signal-safe calls here: nothing has been written, so there is nothing to save.
    static const char msg[] = "interrupted while loading: nothing was written\n";
    ssize_t ignored = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    (void)ignored;
    ::_exit(130);
  }
  if (interrupted_flag.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

}  // namespace

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGXFSZ, SIG_IGN);
}

std::atomic<bool>& interrupted() { return interrupted_flag; }

void set_loading(bool on) { loading_flag.store(on); }

}  // namespace lg
