// Writes polygran's settled benchmark tile (the checkpoint bench_step caches)
// as a LAMMPS data file for `atom_style body rounded/polygon`.
//
//   export_pile CHECKPOINT OUT.data ROUNDING_DIAMETER_MM [EXTRA_SHRINK_MM]
//
// Units of the data file: LAMMPS `units lj` read as millimetre-gram-millisecond
// (force 1 N): lengths mm, masses g, velocities mm/ms (= m/s), angular
// momenta g mm^2/ms. Each polygon is shrunk towards its centre of mass by the
// rounding radius (edges moved inwards along their normals), so that the
// rounded outline LAMMPS sees has the same flat edges as polygran's polygon;
// EXTRA_SHRINK_MM (default 0) moves the edges further in, to take up the
// overlaps of polygran's settled pile, which LAMMPS' stiffer vertex-edge
// springs would otherwise meet as deep penetrations.
// Mass and moment of inertia are polygran's (density 5000 kg/m^2).
//
// Also prints, on stdout, one line "walls XLO XHI YLO" (mm): the inner faces
// of polygran's left, right walls and floor, for fix wall/body/polygon.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>

#include "io/checkpoint.h"

using namespace polygran;

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::cerr << "usage: export_pile CHECKPOINT OUT.data ROUNDING_DIAMETER_MM [EXTRA_SHRINK_MM]\n";
    return 2;
  }
  const double rounding = std::stod(argv[3]);  // mm
  const double extra = argc == 5 ? std::stod(argv[4]) : 0.0;  // mm
  Checkpoint ck;
  try {
    ck = read_checkpoint(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "export_pile: " << e.what() << "\n";
    return 1;
  }
  const Particles& p = ck.particles;
  const int n = p.size();
  if (n == 0) {
    std::cerr << "export_pile: no particles in " << argv[1] << "\n";
    return 1;
  }
  const double mm = 1e3, g = 1e3;  // m -> mm, kg -> g
  int nmax = 0;
  double ymax = -1e300, xmin = 1e300, xmax = -1e300;
  for (int k = 0; k < n; ++k) {
    nmax = std::max(nmax, p.corner_count[k]);
    for (int m = 0; m < p.corner_count[k]; ++m) {
      const Vec2 c = p.world_corners[p.corner_begin[k] + m];
      ymax = std::max(ymax, c.y() * mm);
      xmin = std::min(xmin, c.x() * mm);
      xmax = std::max(xmax, c.x() * mm);
    }
  }
  // Walls: inner faces = the extreme corners of the floor, left, right walls.
  double wall_xlo = xmin, wall_xhi = xmax, wall_ylo = 0.0;
  for (const Wall& w : ck.walls) {
    double wx0 = 1e300, wx1 = -1e300, wy1 = -1e300;
    for (const Vec2& c : w.corners) {
      wx0 = std::min(wx0, c.x() * mm);
      wx1 = std::max(wx1, c.x() * mm);
      wy1 = std::max(wy1, c.y() * mm);
    }
    if (w.name == "left") wall_xlo = wx1;
    if (w.name == "right") wall_xhi = wx0;
    if (w.name == "floor") wall_ylo = wy1;
  }

  FILE* f = std::fopen(argv[2], "w");
  if (!f) {
    std::cerr << "export_pile: cannot write " << argv[2] << "\n";
    return 1;
  }
  std::fprintf(f, "polygran settled tile (%d polygons), units lj = mm g ms\n\n", n);
  std::fprintf(f, "%d atoms\n1 atom types\n%d bodies\n\n", n, n);
  std::fprintf(f, "%.6f %.6f xlo xhi\n", wall_xlo - 2.0, wall_xhi + 2.0);
  std::fprintf(f, "%.6f %.6f ylo yhi\n", wall_ylo - 2.0, ymax + 40.0);
  std::fprintf(f, "-0.5 0.5 zlo zhi\n\n");

  std::fprintf(f, "Atoms # body\n\n");
  for (int k = 0; k < n; ++k)
    std::fprintf(f, "%d 1 1 %.10g %.10g %.10g 0\n", k + 1, p.mass[k] * g, p.position[k].x() * mm,
                 p.position[k].y() * mm);

  std::fprintf(f, "\nBodies\n\n");
  for (int k = 0; k < n; ++k) {
    const int nc = p.corner_count[k];
    const Vec2 c0 = p.position[k];
    // Apothem: the distance from the centre of mass to the nearest edge line.
    double apothem = std::numeric_limits<double>::max();
    for (int m = 0; m < nc; ++m) {
      const Vec2 a = p.world_corners[p.corner_begin[k] + m] - c0;
      const Vec2 b = p.world_corners[p.corner_begin[k] + (m + 1) % nc] - c0;
      const Vec2 e = b - a;
      const double d = std::abs(a.x() * e.y() - a.y() * e.x()) / e.norm();
      apothem = std::min(apothem, d * mm);
    }
    const double shrink = 1.0 - (0.5 * rounding + extra) / apothem;
    const double inertia = p.inertia[k] * g * mm * mm;  // g mm^2
    std::fprintf(f, "%d 1 %d\n%d\n", k + 1, 6 + 3 * nc + 1, nc);
    std::fprintf(f, "%.10g %.10g %.10g 0 0 0\n", 0.5 * inertia, 0.5 * inertia, inertia);
    for (int m = 0; m < nc; ++m) {
      const Vec2 r = (p.world_corners[p.corner_begin[k] + m] - c0) * (mm * shrink);
      std::fprintf(f, "%.10g %.10g 0\n", r.x(), r.y());
    }
    std::fprintf(f, "%.6g\n", rounding);
  }

  std::fprintf(f, "\nVelocities\n\n");
  for (int k = 0; k < n; ++k) {
    const double lz = p.inertia[k] * g * mm * mm * p.angular_velocity[k] * 1e-3;  // rad/ms
    std::fprintf(f, "%d %.10g %.10g 0 0 0 %.10g\n", k + 1, p.velocity[k].x(), p.velocity[k].y(),
                 lz);
  }
  std::fclose(f);
  std::printf("walls %.9g %.9g %.9g particles %d nmax %d\n", wall_xlo, wall_xhi, wall_ylo, n, nmax);
  return 0;
}
