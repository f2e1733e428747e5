// Persistence of neighbourhoods: correlation of the particles' motion
// (paper Sec. 8, Fig. 11).
//
// Input: the particle-particle pairs in contact when the stopper is removed
// ("start") and at the end of the run ("end"), as particle indices of the
// same numbering (World indices are stable: particles are never removed),
// and the end configuration with its region labels.
//
// Definitions
//  * Contact persistence (Fig. 11, "percentage of particles which were in
//    contact at the time the stopper was blocking the outlet and at the end"):
//    the fraction of the start pairs that are also end pairs, counted over
//    pairs (bonds), not over particles.
//  * Nearest neighbours at the start: the start contact pairs (graph distance
//    1 in the start contact network). Next-nearest neighbours: pairs that are
//    not in contact but share a common contact partner at the start (graph
//    distance exactly 2). No Delaunay or distance shells: the contact network
//    is the neighbourhood that cohesion acts on.
//  * "Not more than 1 particle diameter distant at the end": the gap between
//    the two polygon outlines at the end, gap = min |a - b| over points a, b
//    of the two polygons (0 when they touch or overlap), is <= max_gap_d * d,
//    max_gap_d = 1 by default, d the mean particle diameter. For discs this is
//    |x_i - x_j| - (r_i + r_j) <= d.
//  * Region C: the pairs whose two particles both carry label C at the end;
//    "all": every start pair.
//  * Counted over particles instead (Fig. 11's caption: "percentage of
//    particles which were nearest neighbours at the start of the simulation
//    and were still in contact at the end"): of the particles with a contact
//    at the start, the fraction still in contact with at least one of their
//    start partners at the end; for C, the particles labelled C at the end
//    (their partners may be anywhere).
#pragma once

#include <vector>

#include "analysis/inputs.h"

namespace polygran::analysis {

struct PairFraction {
  long long pairs = 0;  // pairs considered (particles, for a count over particles)
  long long kept = 0;   // of them, satisfying the criterion at the end
  double fraction() const;  // kept / pairs, NaN for no pair
};

struct PersistenceResult {
  PairFraction contact_all, contact_C;            // start contacts still in contact
  PairFraction particles_all, particles_C;        // particles still touching a start partner
  PairFraction nearest_all, nearest_C;            // start contacts with gap <= max_gap at the end
  PairFraction next_nearest_all, next_nearest_C;  // next-nearest with gap <= max_gap at the end
  double max_gap = 0.0;                           // m, the threshold used
};

// Sorted, first < second, no repeats, self pairs removed.
std::vector<Pair> normalized_pairs(Span<Pair> pairs);

// Pairs at graph distance exactly 2 in the network of `contacts` (sorted).
std::vector<Pair> next_nearest_pairs(Span<Pair> contacts);

// The distance between two convex polygons (0 if they touch or overlap).
double polygon_gap(const Vec2* a, int na, const Vec2* b, int nb);

PersistenceResult persistence(Span<Pair> start_contacts, Span<Pair> end_contacts,
                              const GrainsView& end_grains, Span<int> end_labels,
                              double diameter, double max_gap_d = 1.0);

}  // namespace polygran::analysis
