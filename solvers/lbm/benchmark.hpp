#pragma once
// Kernel benchmark: million lattice-cell updates per second (MLUPS) of the full time step on a
// periodic cube (what `rotorcouple bench lbm` prints). Measured, never asserted.

#include <cstdint>
#include <string>

#include "solvers/lbm/solver.hpp"

namespace rotorcouple::lbm {

struct BenchmarkOptions {
  int cells_per_side = 128;
  int threads = 0;  // 0 = OpenMP default
  Precision precision = Precision::Double;
  int steps = 0;    // timed steps; 0 = enough for about one second
  int repeats = 1;  // time the steps this many times, report the fastest (busy machines)
  double smagorinsky_constant = 0.1;  // subgrid model on, as in production runs
  // Forces on a disk-shaped slab (radius n/4, two cells thick) through the centre, to measure
  // the cost of the separate forcing passes.
  bool forced_disk = false;
  // Grid refinement (refinement.hpp): the cube is level 0 and one finer level covers its middle
  // half along every axis (an eighth of the volume at twice the resolution).
  bool refined = false;
  // Actuator lines (actuator_line.hpp): four blades of radius n/4 turning in the plane z = n/2
  // with the tip at half a cell per step, 40 elements per blade from 0.2 R, the default
  // anisotropic kernel and kernel sampling. Every step places the lines, builds the stencil,
  // samples the air and projects the forces (what run_lines does besides the blade elements).
  bool lines = false;
};

struct BenchmarkResult {
  double mlups = 0.0;
  std::int64_t cells = 0;
  int threads = 0;
  Precision precision = Precision::Double;
  int bytes_per_cell = 0;        // population storage per cell (19 values)
  int bytes_moved_per_cell = 0;  // memory traffic per cell and step (38 values)
  int steps = 0;
  double seconds = 0.0;  // wall time of the timed steps
  // CPU time of the process over the timed steps / (seconds x threads): well below 1 means the
  // machine was busy and mlups understates the kernel.
  double cpu_utilization = 0.0;
  std::int64_t forced_cells = 0;
  double smagorinsky_constant = 0.0;
  // Refined: mlups counts the real cell updates (level-0 fluid cells once, level-1 cells twice
  // per level-0 step), fine_equivalent_mlups those of a uniform lattice at the fine spacing over
  // the whole cube ((2n)^3 cells, two steps) in the same time; cells is the real cells.
  bool refined = false;
  double fine_equivalent_mlups = 0.0;
  // Lines: the elements, the mean distinct stencil cells per step, and the share of the step's
  // wall time spent on the lines (stencil, sampling, projection).
  int line_elements = 0;
  double line_cells = 0.0;
  double line_time_fraction = 0.0;
};

BenchmarkResult run_kernel_benchmark(const BenchmarkOptions& options);
BenchmarkResult run_kernel_benchmark(int cells_per_side, int threads, Precision precision,
                                     int steps);

// {"mlups": ..., "cells": ..., "threads": ..., "precision": "double", "bytes_per_cell": ...}
std::string to_json(const BenchmarkResult& result);

}  // namespace rotorcouple::lbm
