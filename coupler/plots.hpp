#pragma once
// Plots of a coupled run, made with gnuplot (a well-kept Debian package; optional: without it
// the scripts and data are still written and the log says so). Written to <output>/plots:
//   convergence.dat/.gp -> convergence.png  controls of every rotor and the convergence
//                                           measures (log scale, with their tolerances) vs cycle
//   disk_<rotor>.dat/.gp -> disk_<rotor>.png polar contours (pm3d map) of c_CFD's M²c_n and of
//                                           Δc's M²c_n over the disk seen from above, nose up
//                                           (ψ = 0 aft at the bottom, ψ = 90° to the right for a
//                                           counter-clockwise rotor)
//   flow_slice.gp -> flow_slice.png         if the CFD wrote <cycle folder>/flow_slice.dat
//                                           (adapters/flow_slice.hpp: grid blocks "a_m z_m
//                                           speed_m_s w_m_s" in a plane through the rotor axis;
//                                           the LBM memory adapter writes it), the velocity
//                                           magnitude and vertical velocity of the last cycle
// gnuplot is run through Boost.Process from an argv list (no shell), in the plots folder, with
// its output in gnuplot.log and a time limit.

#include <filesystem>
#include <string>
#include <vector>

#include "coupler/history.hpp"

namespace rotorcouple::coupler {

// Writes the data files and scripts (cheap; after every cycle).
void write_plot_data(const std::filesystem::path& dir, const std::vector<CycleRecord>& history,
                     const std::vector<RotorMaps>& maps,
                     const std::filesystem::path& flow_slice = {});

struct PlotRun {
  std::vector<std::filesystem::path> images;  // PNG files made
  std::string note;  // why there are none or fewer than scripts ("gnuplot not found ..."), or ""
};

// Runs gnuplot on every script in dir (if gnuplot is on the PATH).
PlotRun render_plots(const std::filesystem::path& dir, double timeout_s = 60.0);

}  // namespace rotorcouple::coupler
