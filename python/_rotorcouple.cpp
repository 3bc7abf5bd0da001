// The C++ side of the rotorcouple Python module (python/rotorcouple/__init__.py is the API users
// call; docs/python.md). Three things cross the boundary:
//   validate_case(text, path)      the case loader's checks, its InputError as
//                                  rotorcouple.InputError (file, location, value, expected);
//   run_command(args, progress)    the rotorcouple program in this process (cli::run_application),
//                                  with the GIL released; every line it writes to stderr goes to
//                                  progress(line), and a Python exception raised there (Ctrl-C
//                                  included) stops the command at its next line;
//   read_airload_map / read_inflow_map(path)   disk maps (CSV or JSON, docs/maps.md) as numpy.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <ostream>
#include <sstream>
#include <streambuf>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "airloads/input_error.hpp"
#include "airloads/map_io.hpp"
#include "cli/application.hpp"
#include "coupler/case.hpp"

namespace py = pybind11;

namespace {

// Thrown through the command when the progress callback raised: not a std::exception, so the
// program's own handlers (which turn std::exception into exit status 1) let it pass; the Python
// error it stands for is restored once the command has unwound.
struct CallbackRaised {};

// A stream buffer that hands complete lines to a Python callable and keeps the whole text for
// error messages. Lines may come from the command's worker threads (a sweep's parallel points):
// they are serialised, and only the thread that started the command unwinds on a Python error;
// the others keep it for the end.
class LineSink : public std::streambuf {
 public:
  explicit LineSink(py::object callback) : callback_(std::move(callback)) {}

  const std::string& text() const { return text_; }
  // The Python error raised by the callback, if any (restored by the caller with the GIL held).
  std::optional<py::error_already_set>& error() { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    put(&ch, 1);
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    put(s, static_cast<std::size_t>(n));
    return n;
  }

 private:
  void put(const char* s, std::size_t n) {
    std::vector<std::string> lines;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      text_.append(s, n);
      line_.append(s, n);
      std::size_t at;
      while ((at = line_.find('\n')) != std::string::npos) {
        lines.push_back(line_.substr(0, at));
        line_.erase(0, at + 1);
      }
    }
    for (const std::string& line : lines)
      deliver(line);
  }

  // Lock order: the GIL, then mutex_ (put() takes mutex_ alone and lets go before this).
  void deliver(const std::string& line) {
    bool failed = false;
    {
      py::gil_scoped_acquire gil;
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) {
        try {
          // Ctrl-C sets a flag the interpreter checks only when it runs: check it here, so that
          // a long run stops at its next progress line.
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
          if (!callback_.is_none()) callback_(line);
        } catch (py::error_already_set& e) {
          error_.emplace(std::move(e));
        }
      }
      failed = error_.has_value();
    }
    if (failed && std::this_thread::get_id() == owner_) throw CallbackRaised{};
  }

  py::object callback_;
  std::thread::id owner_ = std::this_thread::get_id();
  std::mutex mutex_;
  std::string text_;
  std::string line_;
  std::optional<py::error_already_set> error_;
};

// rotorcouple.InputError(message, file, location, value, expected): the Python class lives in
// rotorcouple/_errors.py so that it can be documented, subclassed and caught without this module.
[[noreturn]] void raise_input_error(const rotorcouple::InputError& e) {
  const py::object type = py::module_::import("rotorcouple._errors").attr("InputError");
  const py::object error = type(e.what(), e.file(), e.location(), e.value(), e.expected());
  PyErr_SetObject(type.ptr(), error.ptr());
  throw py::error_already_set();
}

py::tuple run_command(const std::vector<std::string>& args, py::object progress) {
  LineSink sink(std::move(progress));
  std::ostringstream out;
  std::ostream err(&sink);
  // With badbit in the exception mask the stream rethrows what the buffer throws (CallbackRaised)
  // instead of swallowing it into its state.
  err.exceptions(std::ios::badbit);
  int status = 0;
  {
    py::gil_scoped_release no_gil;
    try {
      status = rotorcouple::cli::run_application(args, out, err);
    } catch (...) {
      // After the callback raised, the stream is bad and every later write throws (badbit is
      // in its mask), so the command unwinds at its next write whatever catches the first
      // exception on the way: what comes out may be CallbackRaised or std::ios_base::failure.
      // Either way the Python error is the cause. Anything else is the command's own.
      if (!sink.error()) throw;
    }
  }
  if (sink.error()) {
    sink.error()->restore();
    throw py::error_already_set();
  }
  return py::make_tuple(status, out.str(), sink.text());
}

// A map file as the dict rotorcouple.maps reads: kind, rotor, grid and the named fields.
py::dict map_dict(const char* kind, const std::string& rotor,
                  const rotorcouple::airloads::DiskGrid& grid, py::dict fields) {
  py::dict d;
  d["kind"] = kind;
  d["rotor"] = rotor;
  d["r_R"] = Eigen::ArrayXd(grid.r_R());
  d["n_psi"] = grid.n_psi();
  d["fields"] = std::move(fields);
  return d;
}

py::dict airload_map_dict(const rotorcouple::airloads::AirloadMapFile& f) {
  py::dict fields;
  fields["M2cn"] = Eigen::ArrayXXd(f.map.M2cn);
  fields["M2cc"] = Eigen::ArrayXXd(f.map.M2cc);
  fields["M2cm"] = Eigen::ArrayXXd(f.map.M2cm);
  return map_dict("airload_map", f.rotor, f.map.grid, std::move(fields));
}

py::dict inflow_map_dict(const rotorcouple::airloads::InflowMapFile& f) {
  py::dict fields;
  fields["inflow_ratio"] = Eigen::ArrayXXd(f.map.inflow_ratio);
  return map_dict("inflow_map", f.rotor, f.map.grid, std::move(fields));
}

bool is_json(const std::filesystem::path& path) {
  return path.extension() == ".json";
}

}  // namespace

PYBIND11_MODULE(_rotorcouple, m) {
  m.doc() = "rotorcouple's C++ core; use the rotorcouple package, not this module";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const rotorcouple::InputError& e) {
      raise_input_error(e);
    }
  });

  m.def(
      "validate_case",
      [](const std::string& text, const std::string& path) {
        (void)rotorcouple::coupler::parse_case(text, path);
      },
      py::arg("text"), py::arg("path"),
      "Checks a case's JSON text as the program's loader does; relative paths resolve against "
      "path's folder. Raises rotorcouple.InputError.");
  m.def("run_command", &run_command, py::arg("args"), py::arg("progress") = py::none(),
        "Runs `rotorcouple ARGS...` in this process: (exit status, stdout, stderr); every stderr "
        "line is passed to progress(line) as it is written.");
  m.def(
      "read_airload_map",
      [](const std::string& path) {
        namespace a = rotorcouple::airloads;
        return airload_map_dict(is_json(path) ? a::read_airload_map_json(path)
                                              : a::read_airload_map_csv(path));
      },
      py::arg("path"));
  m.def(
      "read_inflow_map",
      [](const std::string& path) {
        namespace a = rotorcouple::airloads;
        return inflow_map_dict(is_json(path) ? a::read_inflow_map_json(path)
                                             : a::read_inflow_map_csv(path));
      },
      py::arg("path"));
  m.attr("__version__") = ROTORCOUPLE_VERSION;
}
