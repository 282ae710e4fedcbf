#include "bridge.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "law.hpp"
#include "smclab/core/error.hpp"

namespace py = pybind11;

namespace smclab::python {

bool RunInterruptible(const Work& work, const py::object& callback) {
  try {
    RethrowLawError();  // one a Python law raised in an earlier call is not this call's
  } catch (...) {
  }
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::condition_variable cv;
  std::deque<core::ProgressEvent> events;
  bool done = false;
  std::exception_ptr error;
  const bool want_events = !callback.is_none();
  core::ProgressCallback progress;
  if (want_events) {
    progress = [&](const core::ProgressEvent& e) {
      std::lock_guard<std::mutex> lock(mu);
      events.push_back(e);
      cv.notify_one();
    };
  }
  std::thread worker([&] {
    try {
      work(&stop, progress);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mu);
    done = true;
    cv.notify_one();
  });
  bool interrupted = false;
  std::exception_ptr callback_error;
  while (true) {
    std::deque<core::ProgressEvent> batch;
    bool finished = false;
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mu);
      cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done || !events.empty(); });
      batch.swap(events);
      finished = done;
    }
    for (const core::ProgressEvent& e : batch) {
      if (callback_error) break;
      try {
        callback(py::dict(py::arg("stage") = e.stage, py::arg("done") = e.done,
                          py::arg("total") = e.total, py::arg("detail") = e.detail));
      } catch (...) {  // a raising callback stops the work like a Ctrl-C, then re-raises
        callback_error = std::current_exception();
        stop.store(true);
      }
    }
    if (finished) break;
    if (!interrupted && PyErr_CheckSignals() != 0) {
      PyErr_Clear();  // raised again below, once the work has stopped where it may
      interrupted = true;
      stop.store(true);
    }
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (callback_error) std::rethrow_exception(callback_error);
  RethrowLawError();  // a Python law raised: its exception, not the failed run it caused
  if (error) {
    try {
      std::rethrow_exception(error);
    } catch (const core::Interrupted&) {
      if (!interrupted) throw;
    }
  }
  return interrupted;
}

[[noreturn]] void RaiseInterrupted(const std::string& what) {
  PyErr_SetString(PyExc_KeyboardInterrupt, what.c_str());
  throw py::error_already_set();
}

}  // namespace smclab::python
