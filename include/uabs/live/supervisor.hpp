#pragma once
/// \file supervisor.hpp
/// `uabs live` runs its work in a child process that the command's own process watches
/// (docs/live.md, "Faults and restarts"). Embedded SUMO (libsumo) runs inside the live
/// process, and SUMO 1.15 aborts on some inputs (its assertions: e.g. a net whose junction
/// requests are out of order aborts at load); an abort cannot be caught inside the process
/// that aborts. The watching parent turns the child's death by a signal into run.jsonl's
/// end line and exit status 2, so a supervisor (systemd, docker) sees an ending it can act
/// on, with SUMO's last words, instead of a core dump.

#include <filesystem>
#include <functional>

namespace uabs::live {

/// Runs `work` (it returns the exit status) in a child process and returns the child's
/// exit status. SIGINT and SIGTERM to this process reach the child; the child dies with
/// this process (a kill -9 of it kills both, as it killed the one process before). When
/// the child dies by a signal, or ends by the embedded hang watchdog, and wrote no end line,
/// the parent appends one to <state>/live/run.jsonl: cause "sumo_failed" when the simulation
/// runs in the process (embedded libsumo) or had not started yet, else "crashed", and a
/// message naming the signal with SUMO's stderr of the start. Returns 2 then (the hang:
/// its own status, 4).
int superviseLive(const std::filesystem::path& state, const std::function<int()>& work);

}  // namespace uabs::live
