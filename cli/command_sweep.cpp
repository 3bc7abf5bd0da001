// rotorcouple sweep CASE.json --set POINTER=A:B:N [--set ...] [--command trim|run] [--output DIR]
//                  [--jobs J] [--json]
// The case over a grid of values of its keys (coupler/sweep.hpp): each point in its own folder,
// warm-started from the last finished one, failed points marked, a stopped sweep resumed by
// running the same command again. Prints a table (or with --json the sweep.json document) and
// exits 0 when every point converged, 1 otherwise.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <thread>

#include "airloads/input_error.hpp"
#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "cli/text_format.hpp"
#include "coupler/case.hpp"
#include "coupler/sweep.hpp"

namespace rotorcouple::cli {
namespace {

coupler::SweepCommand sweep_command(const Arguments& args) {
  const std::string c = args.option("command").value_or("trim");
  if (c == "trim") return coupler::SweepCommand::trim;
  if (c == "run") return coupler::SweepCommand::run;
  throw InputError("", "command line", "'--command " + c + "'", "--command trim or --command run");
}

std::string table(const coupler::SweepResult& r) {
  std::string out = "point";
  for (const coupler::SweepAxis& a : r.axes)
    out += "  " + a.pointer;
  out += "  converged  rotor  collective  cyc cos  cyc sin  CT         CQ\n";
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const coupler::SweepPoint& p = r.points[i];
    std::string head = printf_text("%5.0f", static_cast<double>(i));
    for (double v : p.values)
      head += "  " + printf_text("%-12.6g", v);
    head += p.failed ? "  FAILED   " : (p.converged ? "  yes      " : "  no       ");
    if (p.rotors.empty()) out += head + "  " + p.message + "\n";
    for (const nlohmann::json& rotor : p.rotors) {
      const auto& c = rotor.at("controls_deg");
      out += head + "  " + rotor.at("name").get<std::string>() +
             printf_text("  %10.4f", c.at("collective").get<double>()) +
             printf_text(" %8.4f", c.at("cyclic_cos").get<double>()) +
             printf_text(" %8.4f", c.at("cyclic_sin").get<double>()) +
             printf_text("  %.7f", rotor.at("CT").get<double>()) +
             printf_text("  %.8f\n", rotor.at("CQ").get<double>());
    }
  }
  return out;
}

}  // namespace

int run_sweep(const Arguments& args, std::ostream& out, std::ostream& err) {
  const std::filesystem::path case_file = args.positional().at(0);
  std::vector<coupler::SweepAxis> axes;
  for (const std::string& s : args.all("set"))
    axes.push_back(coupler::parse_sweep_axis(s));
  coupler::SweepOptions o;
  o.command = sweep_command(args);
  const coupler::Case c = coupler::load_case(case_file);
  o.output_dir = args.option("output") ? std::filesystem::path(*args.option("output"))
                                       : c.output.dir.parent_path() / (c.name + "-sweep");
  // Trims are single-threaded: one point per core. A coupled run uses the cores itself.
  const long cores = std::max(1u, std::thread::hardware_concurrency());
  o.jobs = static_cast<int>(
      args.integer("jobs").value_or(o.command == coupler::SweepCommand::trim ? cores : 1));
  if (o.jobs < 1)
    throw InputError("", "command line", "'--jobs " + std::to_string(o.jobs) + "'",
                     "--jobs with a count >= 1");
  const coupler::SweepResult r = coupler::run_sweep(
      case_file, axes, o, [&](std::size_t i, std::size_t n, const coupler::SweepPoint& p) {
        err << "rotorcouple sweep: point " << i + 1 << " of " << n << ": "
            << (p.failed ? "failed: " + p.message
                         : (p.converged ? "converged" : "not converged: " + p.message))
            << (p.resumed ? " (from the earlier sweep)" : "") << "\n";
      });
  bool all_converged = true;
  for (const coupler::SweepPoint& p : r.points)
    all_converged = all_converged && p.converged;
  if (args.flag("json"))
    out << coupler::sweep_json(r).dump(2) << "\n";
  else
    out << table(r) << "table: " << (o.output_dir / "sweep.csv").string() << "\n";
  return all_converged ? 0 : 1;
}

}  // namespace rotorcouple::cli
