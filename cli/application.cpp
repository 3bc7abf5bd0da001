#include "cli/application.hpp"

#include <exception>
#include <ostream>

#include "airloads/input_error.hpp"
#include "cli/commands.hpp"

namespace rotorcouple::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"check",
       "check CASE.json [--json]",
       "validate a case file and print a summary (solidity, tip Mach, disk loading, Lock number)",
       {1, 1, {"json"}, {}},
       run_check},
      {"airfoil",
       "airfoil TABLE [--alpha-deg A --mach M] [--json]",
       "summarise an airfoil table (C81 or CSV), or print cl, cd, cm at one point",
       {1, 1, {"json"}, {"alpha-deg", "mach"}},
       run_airfoil},
      {"trim",
       "trim CASE.json [--fixed-controls] [--maps DIR] [--json]",
       "comprehensive model alone: controls, flapping, CT, CQ, CP, FM, thrust, torque, power "
       "(--fixed-controls: at the case's controls, without its trim block; --maps DIR: the "
       "rotors' airload and inflow maps on their exchange grids)",
       {1, 1, {"json", "fixed-controls"}, {"maps"}},
       run_trim},
      {"cfd",
       "cfd CASE.json [--output DIR] [--vtk FILE] [--json]",
       "the case's CFD alone, with the initial trim's state and the case's /cfd/load loading",
       {1, 1, {"json"}, {"output", "vtk"}},
       run_cfd},
      {"run",
       "run CASE.json [--output DIR] [--resume] [--fixed-controls] [--json]",
       "coupled run: trim, CFD, delta airloads, retrim to convergence (restartable with --resume; "
       "--fixed-controls: at the case's controls, without its trim block); with /coupling/mode "
       "\"tight\" the blades marched with the lattice's actuator lines, trimmed while marching "
       "(outputs in DIR/tight)",
       {1, 1, {"json", "resume", "fixed-controls"}, {"output"}},
       run_run},
      {"sweep",
       "sweep CASE.json --set POINTER=A:B:N [--set ...] [--command trim|run] [--output DIR] "
       "[--jobs J] [--json]",
       "the case over a grid of values of its keys (N values from A to B per --set): one "
       "folder per point, warm-started from its neighbour, a CSV/JSON table and a CQ-CT plot; "
       "running it again resumes",
       {1, 1, {"json"}, {"set", "command", "output", "jobs"}},
       run_sweep},
      {"bench",
       "bench lbm [--cells N] [--threads T] [--precision double|float] [--refined | --lines] "
       "[--json]\n"
       "  bench fv [--cells N] [--steps MAX] [--threads T] [--json]\n"
       "  bench comprehensive [CASE.json | --airfoil TABLE] [--repeats K] [--json]",
       "lattice-Boltzmann kernel speed (MLUPS) on an N^3 periodic box; finite-volume hover disk "
       "to a 1e-6 residual drop (cells, iterations, seconds, time per phase); time of one "
       "periodic rotor response (ms)",
       {1,
        2,
        {"json", "forced-disk", "refined", "lines"},
        {"cells", "threads", "precision", "steps", "repeats", "smagorinsky", "airfoil"}},
       run_bench},
      {"serve-request",
       "serve-request CYCLE_DIR --case CASE.json [--json]",
       "answer one file-adapter request (docs/file-adapter.md) with the case's built-in LBM",
       {1, 1, {"json"}, {"case"}},
       run_serve_request},
  };
  return table;
}

namespace {
void print_usage(std::ostream& os) {
  os << "usage: rotorcouple <command> [arguments]\n\ncommands:\n";
  for (const Command& c : commands())
    os << "  " << c.synopsis << "\n      " << c.description << "\n";
  os << "\nexit status: 0 success, 1 not converged or run-time failure, 2 bad input\n"
        "documentation: docs/ (case-format.md, airfoil-tables.md, ...)\n";
}
}  // namespace

int run_application(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage(args.empty() ? err : out);
    return args.empty() ? exit_bad_input : exit_success;
  }
  for (const Command& c : commands()) {
    if (c.name != args[0]) continue;
    try {
      const Arguments parsed(std::vector<std::string>(args.begin() + 1, args.end()), c.spec);
      return c.run(parsed, out, err);
    } catch (const InputError& e) {
      err << "rotorcouple " << c.name << ": error: " << e.what() << "\n";
      return exit_bad_input;
    } catch (const std::exception& e) {
      err << "rotorcouple " << c.name << ": failed: " << e.what() << "\n";
      return exit_not_converged;
    }
  }
  err << "rotorcouple: unknown command '" << args[0] << "'\n\n";
  print_usage(err);
  return exit_bad_input;
}

}  // namespace rotorcouple::cli
