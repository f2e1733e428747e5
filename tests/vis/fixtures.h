// Small scenes built in memory for the tests of vis/: particles, walls and
// contacts in the format of docs/output-format.md.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "vis/frame.h"

class vtkPolyData;

namespace polygran::vis::test {

constexpr double kPi = 3.14159265358979323846;

struct Particle {
  double x = 0, y = 0;  // centre, m
  double r = 0.5e-3;    // circumradius, m
  int corners = 15;
  int layer = 0;
  int region = 0;
  double vx = 0, vy = 0;
  int contacts = 0;
  double kinetic_energy = 0;
};

// Area of a regular polygon of circumradius r with n corners.
double polygon_area(double r, int n);

// Particles as polygon cells with the cell arrays of the output format
// (id = index, layer, corners, radius, velocity, angular_velocity, contacts,
// kinetic_energy, center; region if with_region).
vtkSmartPointer<vtkPolyData> make_particles(const std::vector<Particle>& particles,
                                            bool with_region = false);

struct Wall {
  double x0, y0, x1, y1;  // rectangle, m
  std::string name;
  bool active = true;
};
vtkSmartPointer<vtkPolyData> make_walls(const std::vector<Wall>& walls);
// Walls as arbitrary convex quadrilaterals (x0, y0, ..., x3, y3), all active.
vtkSmartPointer<vtkPolyData> make_wall_quads(const std::vector<std::array<double, 8>>& quads);

struct Contact {
  int i = 0, j = 0;  // particle ids; j = -1 - wall for a wall contact
  double s1x = 0, s1y = 0, s2x = 0, s2y = 0;
  double normal_force = 0;    // N, repulsive
  double cohesive_force = 0;  // N, attractive
};
vtkSmartPointer<vtkPolyData> make_contacts(const std::vector<Contact>& contacts);

// A box of inner width w and height h on a floor split by an outlet of width
// `outlet` in its middle (floor top at y = 0), a collecting floor below.
std::vector<Wall> crater_box(double w, double h, double outlet, double thickness,
                             double collect_y);

// A heap of particles in layers of `rows_per_layer` rows on y = 0, centred at
// x = 0, rows shrinking by one particle per row on each side.
std::vector<Particle> heap(int base_count, int rows, int rows_per_layer, double r,
                           double spacing = 2.1);

// Writes a run folder (series.pvd + frames/*.vtp) of the given frames, with
// field data TimeValue, k_coh and frame. Returns the folder.
std::filesystem::path write_run(const std::filesystem::path& dir,
                                const std::vector<FrameData>& frames);

// A fresh, empty folder under the test output directory.
std::filesystem::path scratch_dir(const std::string& name);

}  // namespace polygran::vis::test
