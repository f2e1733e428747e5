// Contact geometry and coordination (paper Sec. 2 Fig. 3, Sec. 6 Fig. 9).
//
// Contact length l (the chord S1 S2 of paper Fig. 2, Eq. 0.1) in particle
// diameters, l / d, and overlap area in diameters squared, A / d^2: mean,
// spread and histogram. By default only particle-particle contacts count
// (Fig. 3: "contact length of neighbouring particles"); wall contacts can be
// included. A contact counts when its particles are selected (both of them
// for a particle pair, particle i for a wall contact).
//
// Contacts per particle z_p (Fig. 9): the number of contact records in which
// p takes part, as i or as j. Wall contacts count by default (the `contacts`
// array of the particle frames counts them as well); z = 0 (rattlers, or a
// grain in flight) is part of the mean. Means and distributions per region
// A, B, C and over A+B+C together (Fig. 9: "averaged over regions A, B and C").
#pragma once

#include <vector>

#include "analysis/histogram.h"
#include "analysis/inputs.h"

namespace polygran::analysis {

struct ContactStatsOptions {
  bool include_wall_contacts = false;
  Span<unsigned char> include;  // selected particles; empty: all
  int bins = 40;                // histogram bins over [0, largest value]
};

struct ContactStatistics {
  double diameter = 0.0;   // d (m) the values are divided by
  Summary length;          // l / d
  Summary area;            // A / d^2
  Histogram length_histogram;  // of l / d
  Histogram area_histogram;    // of A / d^2
};

ContactStatistics contact_statistics(Span<ContactSample> contacts, double diameter,
                                     const ContactStatsOptions& options = ContactStatsOptions());

// z_p for p = 0 .. particle_count - 1.
std::vector<int> contacts_per_particle(int particle_count, Span<ContactSample> contacts,
                                       bool count_wall_contacts = true);

struct Coordination {
  int particles = 0;                     // in the region
  double mean = kNaN;                    // mean z
  double rattler_fraction = kNaN;        // fraction with z = 0
  std::vector<long long> distribution;   // distribution[z]: particles with z contacts
};

struct CoordinationStatistics {
  Coordination A, B, C, all;  // all: A + B + C
};

// Statistics of z over the labelled particles (labels as region_labels()).
CoordinationStatistics coordination_statistics(Span<int> labels, Span<ContactSample> contacts,
                                               bool count_wall_contacts = true);

}  // namespace polygran::analysis
