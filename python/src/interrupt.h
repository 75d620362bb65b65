#pragma once
// Long calls that Ctrl-C stops and that other Python threads run beside: the work runs on a
// worker thread without the GIL, while the calling thread wakes every 50 ms, takes the GIL for a
// moment and lets Python run its signal handlers (PyErr_CheckSignals). When a handler raises
// (KeyboardInterrupt from Ctrl-C's default handler), the work's stop token is requested, the
// call waits for the work to notice (it checks the token between its steps, through Deadline)
// and raises that exception. Python runs signal handlers in the main thread only, so a call made
// from another thread is not interrupted; it still releases the GIL.
#include <pybind11/pybind11.h>

#include <chrono>
#include <future>
#include <stop_token>
#include <type_traits>

#include "bindings.h"

namespace voxprm::python {

/// How often the calling thread checks for Python signals while the work runs.
inline constexpr std::chrono::milliseconds kSignalCheckInterval{50};

/// Runs `work(std::stop_token)` as described above and returns its value; its exceptions pass
/// through. @pre the GIL is held. @throws py::error_already_set what a signal handler raised
template <class F>
std::invoke_result_t<F&, std::stop_token> runInterruptible(F&& work) {
  std::stop_source stop;
  std::future<std::invoke_result_t<F&, std::stop_token>> done;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    done =
        std::async(std::launch::async, [&work, token = stop.get_token()] { return work(token); });
    while (done.wait_for(kSignalCheckInterval) != std::future_status::ready) {
      const py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        break;
      }
    }
    if (interrupted) {
      stop.request_stop();
      done.wait();  // the work's own end (a timeout status, or an exception) is dropped
    }
  }
  if (interrupted) throw py::error_already_set();  // the GIL is held again; the error is set
  return done.get();
}

}  // namespace voxprm::python
