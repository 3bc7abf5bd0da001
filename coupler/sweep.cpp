#include "coupler/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>

#include "airloads/input_error.hpp"
#include "airloads/text_file.hpp"
#include "coupler/case.hpp"
#include "coupler/cfd_setup.hpp"
#include "coupler/comprehensive_setup.hpp"
#include "coupler/coupled_run.hpp"
#include "coupler/json_number.hpp"
#include "coupler/plots.hpp"
#include "coupler/restart_state.hpp"
#include "coupler/rotor_report.hpp"
#include "coupler/rotor_trim.hpp"

namespace rotorcouple::coupler {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void bad_axis(std::string_view text, const std::string& expected) {
  throw InputError("", "--set", std::string(text), expected);
}

double number_in(std::string_view text, std::string_view part) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
  if (ec != std::errc() || end != part.data() + part.size() || part.empty())
    bad_axis(text, "POINTER=A:B:N or POINTER=V with numbers A, B, V and a count N >= 1 ('" +
                       std::string(part) + "' is not a number)");
  return v;
}

// A grid value to 12 significant digits: 11.055, not 11.055000000000001 (the rounding of
// a + (b - a) k / (N - 1)) in the tables, the folders' cases and the JSON.
double rounded_value(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", v);
  return std::strtod(text, nullptr);
}

std::string point_dir_name(std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "point-%03zu", i);
  return name;
}

// The next point starts from this one's trim unknowns, kept within the case's bounds.
void warm_start(Case& c, const std::vector<double>& unknowns_rad) {
  if (!c.trim || unknowns_rad.size() != c.trim->unknowns.size()) return;
  for (std::size_t i = 0; i < unknowns_rad.size(); ++i) {
    TrimUnknown& u = c.trim->unknowns[i];
    u.initial_rad = std::clamp(unknowns_rad[i], u.min_rad, u.max_rad);
  }
}

// The unknowns of a coupled run's answer: its rotors' controls, for the rotor-control unknowns
// (the others keep the case's start).
std::vector<double> run_unknowns(const Case& c, const CoupledRunResult& r) {
  std::vector<double> x;
  if (!c.trim || r.history.empty()) return x;
  for (const TrimUnknown& u : c.trim->unknowns) {
    if (!u.rotor || !is_rotor_control(u.control)) return {};
    const RotorCycleRecord& rr = r.history.back().rotors.at(*u.rotor);
    x.push_back(u.control == TrimControl::collective   ? rr.collective_rad
                : u.control == TrimControl::cyclic_cos ? rr.cyclic_cos_rad
                                                       : rr.cyclic_sin_rad);
  }
  return x;
}

void trim_point(const Case& c, SweepPoint& p) {
  const std::vector<comprehensive::RotorModel> models = make_rotor_models(c);
  std::vector<comprehensive::RotorSolution> solutions;
  if (c.trim && !c.trim->targets.empty()) {
    RotorTrimOutcome outcome = solve_rotor_trim(c, models);
    p.converged = outcome.result.converged;
    if (!p.converged) p.message = outcome.result.reason;
    p.unknowns_rad.assign(outcome.result.x.data(),
                          outcome.result.x.data() + outcome.result.x.size());
    solutions = std::move(outcome.rotors);
  } else {
    for (std::size_t i = 0; i < models.size(); ++i)
      solutions.push_back(
          models[i].solve(rotor_controls(c.rotors[i]), rotor_flight_condition(c, i)));
    p.converged = true;
  }
  for (std::size_t i = 0; i < solutions.size(); ++i)
    p.rotors.push_back(rotor_report_json(c.rotors[i].geometry.name, solutions[i]));
}

const char* command_name(SweepCommand c) {
  return c == SweepCommand::run ? "run" : "trim";
}

// A coupled run in <point>/run/, the file adapter's exchange folder included. A point stopped
// part-way (the sweep was killed) continues from its last completed cycle.
void run_point(Case c, const std::string& case_text, const fs::path& dir, SweepPoint& p) {
  CoupledRunOptions o;
  o.output_dir = dir / "run";
  o.case_text = case_text;
  o.run_gnuplot = false;
  c.output.dir = o.output_dir;
  try {
    (void)load_restart(o.output_dir, case_hash(case_text));
    o.resume = true;
  } catch (const std::exception&) {
    o.resume = false;  // no usable restart: from the start
  }
  const std::unique_ptr<adapters::CfdAdapter> cfd = make_cfd_adapter(c);
  const CoupledRunResult r = run_coupled(c, *cfd, o);
  p.converged = r.converged;
  if (!r.converged) p.message = r.stop_reason;
  p.rotors = r.rotors;
  p.unknowns_rad = run_unknowns(c, r);
}

nlohmann::json point_json(const std::vector<SweepAxis>& axes, SweepCommand command,
                          const SweepPoint& p) {
  nlohmann::json values = nlohmann::json::object();
  for (std::size_t a = 0; a < axes.size(); ++a)
    values[axes[a].pointer] = p.values[a];
  return {{"values", values},     {"converged", p.converged},
          {"failed", p.failed},   {"message", p.message},
          {"rotors", p.rotors},   {"unknowns_rad", p.unknowns_rad},
          {"resumed", p.resumed}, {"command", command_name(command)}};
}

// A point an earlier sweep over the same folder answered, with the same command and this very
// case text. Failed points are run again (their cause may have been fixed, and a trim is cheap).
bool resume_point(const fs::path& dir, const std::string& case_text, SweepCommand command,
                  SweepPoint& p) {
  std::error_code ec;
  if (!fs::exists(dir / "result.json", ec) || !fs::exists(dir / "case.json", ec)) return false;
  try {
    if (airloads::read_text_file(dir / "case.json") != case_text) return false;
    const auto j = nlohmann::json::parse(airloads::read_text_file(dir / "result.json"));
    if (j.at("command").get<std::string>() != command_name(command) || j.at("failed").get<bool>())
      return false;
    p.converged = j.at("converged").get<bool>();
    p.message = j.at("message").get<std::string>();
    p.rotors = j.at("rotors");
    p.unknowns_rad = j.at("unknowns_rad").get<std::vector<double>>();
    p.resumed = true;
    return true;
  } catch (const std::exception&) {
    return false;  // unreadable: run the point again
  }
}

// One chain of consecutive points, each warm-started from the last that gave an answer.
void run_chain(const fs::path& case_file, const nlohmann::json& base,
               const std::vector<SweepAxis>& axes, const SweepOptions& o,
               std::vector<SweepPoint>& points, std::size_t from, std::size_t to,
               const std::function<void(std::size_t)>& done) {
  std::vector<double> start;
  for (std::size_t i = from; i < to; ++i) {
    SweepPoint& p = points[i];
    const fs::path dir = o.output_dir / point_dir_name(i);
    try {
      const std::string text = case_at_point(base, axes, p.values).dump(2) + "\n";
      if (!resume_point(dir, text, o.command, p)) {
        fs::create_directories(dir);
        fs::remove(dir / "result.json");  // a stale answer must not outlive a changed case
        airloads::write_text_file_atomically(dir / "case.json", text);
        // Relative paths of the case (airfoil tables) resolve against the original file.
        Case c = parse_case(text, case_file);
        warm_start(c, start);
        if (o.command == SweepCommand::run)
          run_point(std::move(c), text, dir, p);
        else
          trim_point(c, p);
      }
    } catch (const std::exception& e) {
      p.failed = true;
      p.converged = false;
      p.message = e.what();
    }
    if (!p.failed) start = p.unknowns_rad;
    if (!p.resumed) {
      std::error_code ec;
      fs::create_directories(dir, ec);
      airloads::write_text_file_atomically(dir / "result.json",
                                           point_json(axes, o.command, p).dump(2) + "\n");
    }
    done(i);
  }
}

// Two panels from ../sweep.csv: CQ against CT (the polar; against the first axis when the
// thrust is trimmed to one value) and the controls against the first axis. With more than one rotor
// per point the rows alternate rotors: points, not lines.
std::string gnuplot_script(const SweepResult& r) {
  std::size_t rotors = 1;
  for (const SweepPoint& p : r.points)
    if (!p.rotors.empty()) {
      rotors = p.rotors.size();
      break;
    }
  const std::string style = rotors > 1 ? "points pt 7" : "linespoints pt 7";
  // The polar CQ(CT) where the thrust varies; at a trimmed thrust (a speed sweep) CQ against
  // the first axis instead.
  double ct_min = 1e300, ct_max = -1e300;
  for (const SweepPoint& p : r.points)
    for (const nlohmann::json& rotor : p.rotors)
      if (rotor.contains("CT") && rotor.at("CT").is_number()) {
        ct_min = std::min(ct_min, rotor.at("CT").get<double>());
        ct_max = std::max(ct_max, rotor.at("CT").get<double>());
      }
  const bool polar = ct_max > ct_min && ct_max - ct_min > 1e-3 * std::abs(ct_max);
  const std::string axis = r.axes.empty() ? std::string("-") : r.axes.front().pointer;
  // Columns of sweep.csv: point, the axes, converged, failed, rotor, collective, cyclic cos,
  // cyclic sin, CT, CQ, ...
  const std::size_t first_axis = 2, rotor = r.axes.size() + 4;
  auto col = [](std::size_t c) { return "(column(" + std::to_string(c) + "))"; };
  std::ostringstream s;
  s << "# rotorcouple sweep: CQ against CT and the controls against " << axis
    << " (data: ../sweep.csv; failed points are nan and left out)\n"
       "set terminal pngcairo noenhanced size 1400,600\n"
       "set output 'sweep.png'\n"
       "set datafile separator ','\n"
       "set datafile missing 'nan'\n"
       "set grid\n"
       "set multiplot layout 1,2 title 'rotorcouple sweep of "
    << axis << (rotors > 1 ? " (every rotor)" : "") << "'\n"
    << "set key off\n"
       "set xlabel '"
    << (polar ? std::string("CT") : axis) << "'\n"
    << "set ylabel 'CQ'\n"
       "plot '../sweep.csv' every ::1 using "
    << col(polar ? rotor + 4 : first_axis) << ":" << col(rotor + 5) << " with " << style << "\n"
    << "set key top left\n"
       "set xlabel '"
    << axis << "'\n"
    << "set ylabel 'control (deg)'\n"
       "plot '../sweep.csv' every ::1 using "
    << col(first_axis) << ":" << col(rotor + 1) << " with " << style
    << " title 'collective', \\\n"
       "     '' every ::1 using "
    << col(first_axis) << ":" << col(rotor + 2) << " with " << style
    << " title 'cyclic cos', \\\n"
       "     '' every ::1 using "
    << col(first_axis) << ":" << col(rotor + 3) << " with " << style << " title 'cyclic sin'\n"
    << "unset multiplot\n";
  return s.str();
}

}  // namespace

SweepAxis parse_sweep_axis(std::string_view text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0 || text.front() != '/')
    bad_axis(text, "POINTER=A:B:N with a JSON pointer such as /trim/targets/0/value");
  SweepAxis axis;
  axis.pointer = std::string(text.substr(0, eq));
  const std::string_view range = text.substr(eq + 1);
  std::vector<std::string_view> parts;
  std::size_t at = 0;
  while (true) {
    const std::size_t colon = range.find(':', at);
    parts.push_back(
        range.substr(at, colon == std::string_view::npos ? std::string_view::npos : colon - at));
    if (colon == std::string_view::npos) break;
    at = colon + 1;
  }
  if (parts.size() == 1) {
    axis.values = {number_in(text, parts[0])};
    return axis;
  }
  if (parts.size() != 3) bad_axis(text, "POINTER=A:B:N (three parts after '=') or POINTER=V");
  const double a = number_in(text, parts[0]), b = number_in(text, parts[1]);
  const double n = number_in(text, parts[2]);
  if (!(n >= 1.0 && n <= 10000.0 && n == static_cast<double>(static_cast<long>(n))))
    bad_axis(text, "a count N that is a whole number from 1 to 10000");
  const auto count = static_cast<std::size_t>(n);
  for (std::size_t k = 0; k < count; ++k)
    axis.values.push_back(rounded_value(
        count == 1 ? a : a + (b - a) * static_cast<double>(k) / static_cast<double>(count - 1)));
  return axis;
}

std::vector<std::vector<double>> sweep_grid(const std::vector<SweepAxis>& axes) {
  std::vector<std::vector<double>> grid{{}};
  for (const SweepAxis& axis : axes) {
    std::vector<std::vector<double>> next;
    for (const std::vector<double>& point : grid)
      for (double v : axis.values) {
        next.push_back(point);
        next.back().push_back(v);
      }
    grid = std::move(next);
  }
  return grid;
}

nlohmann::json case_at_point(const nlohmann::json& base, const std::vector<SweepAxis>& axes,
                             const std::vector<double>& values) {
  nlohmann::json c = base;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const std::string& pointer = axes[a].pointer;
    nlohmann::json::json_pointer p;
    try {
      p = nlohmann::json::json_pointer(pointer);
    } catch (const nlohmann::json::exception&) {
      throw InputError("", "--set", pointer, "a JSON pointer such as /trim/targets/0/value");
    }
    const bool exists = c.contains(p);
    if (exists && !c.at(p).is_number())
      throw InputError("", "--set", pointer + " = " + c.at(p).dump(),
                       "a key whose value is a number");
    if (!exists &&
        (p.empty() || !c.contains(p.parent_pointer()) || !c.at(p.parent_pointer()).is_object()))
      throw InputError("", "--set", pointer,
                       "a key of the case, or a new key of an object the case has");
    c[p] = values[a];
  }
  return c;
}

SweepResult run_sweep(const fs::path& case_file, const std::vector<SweepAxis>& axes,
                      const SweepOptions& options, const SweepProgress& progress) {
  if (axes.empty()) throw InputError("", "--set", "none", "at least one --set POINTER=A:B:N");
  (void)load_case(case_file);  // the unmodified case must load: its errors name its file
  const nlohmann::json base = nlohmann::json::parse(airloads::read_text_file(case_file));
  for (const SweepAxis& axis : axes)  // every pointer valid before anything runs
    (void)case_at_point(base, {axis}, {axis.values.front()});
  fs::create_directories(options.output_dir);

  SweepResult result;
  result.axes = axes;
  for (std::vector<double>& v : sweep_grid(axes)) {
    SweepPoint p;
    p.values = std::move(v);
    result.points.push_back(std::move(p));
  }
  const std::size_t n = result.points.size();
  const std::size_t jobs =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1, options.jobs)), 1, n);
  std::mutex done_mutex;
  auto done = [&](std::size_t i) {
    const std::lock_guard<std::mutex> lock(done_mutex);
    if (progress) progress(i, n, result.points[i]);
  };
  std::vector<std::thread> threads;
  for (std::size_t j = 0; j < jobs; ++j) {
    const std::size_t from = n * j / jobs, to = n * (j + 1) / jobs;
    threads.emplace_back([&, from, to] {
      run_chain(case_file, base, axes, options, result.points, from, to, done);
    });
  }
  for (std::thread& t : threads)
    t.join();

  airloads::write_text_file_atomically(options.output_dir / "sweep.csv", sweep_csv(result));
  airloads::write_text_file_atomically(options.output_dir / "sweep.json",
                                       sweep_json(result).dump(2) + "\n");
  if (options.write_plots) {
    const fs::path plots = options.output_dir / "plots";
    fs::create_directories(plots);
    airloads::write_text_file_atomically(plots / "sweep.gp", gnuplot_script(result));
    if (options.run_gnuplot) result.plot_images = render_plots(plots).images;
  }
  return result;
}

nlohmann::json sweep_json(const SweepResult& result) {
  nlohmann::json points = nlohmann::json::array();
  for (const SweepPoint& p : result.points) {
    nlohmann::json j = point_json(result.axes, SweepCommand::trim, p);
    for (const char* internal : {"unknowns_rad", "command"})
      j.erase(internal);
    points.push_back(std::move(j));
  }
  return {{"points", points}};
}

std::string sweep_csv(const SweepResult& result) {
  std::ostringstream os;
  os << "point";
  for (const SweepAxis& a : result.axes)
    os << ',' << a.pointer;
  os << ",converged,failed,rotor,collective_deg,cyclic_cos_deg,cyclic_sin_deg,CT,CQ,CP,FM,"
        "coning_deg,flap_cos_deg,flap_sin_deg\n";
  auto number = [](const nlohmann::json& v) {
    return v.is_number() ? round_trip_text(v.get<double>()) : std::string("nan");
  };
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    const SweepPoint& p = result.points[i];
    std::ostringstream head;
    head << i;
    for (double v : p.values)
      head << ',' << round_trip_text(v);
    head << ',' << (p.converged ? 1 : 0) << ',' << (p.failed ? 1 : 0);
    if (p.rotors.empty()) os << head.str() << ",,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan\n";
    for (const nlohmann::json& r : p.rotors) {
      os << head.str() << ',' << r.value("name", std::string());
      for (const char* k : {"collective", "cyclic_cos", "cyclic_sin"})
        os << ',' << number(r.at("controls_deg").at(k));
      for (const char* k : {"CT", "CQ", "CP", "FM"})
        os << ',' << number(r.at(k));
      for (const char* k : {"coning", "cos", "sin"})
        os << ',' << number(r.at("flap_deg").at(k));
      os << '\n';
    }
  }
  return os.str();
}

}  // namespace rotorcouple::coupler
