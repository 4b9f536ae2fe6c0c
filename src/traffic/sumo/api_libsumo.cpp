// Embedded SUMO: the one Api implementation compiled against libsumo, and its embedded-only members.
#include <libsumo/libsumo.h>

#include "api_impl.inc"

namespace uabs::traffic::sumo_detail {

namespace {

/// The watchdog's action, on its own thread: the message on the process's own stderr,
/// then _exit. It allocates only in that thread's own malloc arena, and takes no lock the
/// stuck thread could hold but the watchdog's own (free while the action runs).
void ApiImpl::hangExit() const {
  const std::string text = c_.owner + ": embedded SUMO (libsumo) did not finish " + watchdog_.what() + " within " +
                           numberText(watchdog_.seconds()) +
                           " s (sumo.step_timeout_s / connect_timeout_s); a libsumo call cannot be interrupted, so "
                           "uabs exits with status " +
                           std::to_string(kEmbeddedHangExitStatus) +
                           "; its state is as after kill -9 and a restart resumes\n";
  const ssize_t written = ::write(stderr_fd_ >= 0 ? stderr_fd_ : STDERR_FILENO, text.data(), text.size());
  (void)written;
  ::_exit(kEmbeddedHangExitStatus);  // no destructors: the stuck thread is inside libsumo
}

std::optional<ServerProcess> ApiImpl::takeServer() noexcept { return std::nullopt; }  // no server

}  // namespace

std::unique_ptr<Api> makeEmbeddedApi(const Connection& connection) { return std::make_unique<ApiImpl>(connection); }

}  // namespace uabs::traffic::sumo_detail
