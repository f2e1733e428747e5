// Contact length / overlap area statistics (Fig. 3) and contacts per particle (Fig. 9).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/contacts.h"
#include "analysis/histogram.h"
#include "analysis/profile.h"
#include "contacts/contact.h"
#include "core/particles.h"

namespace polygran::analysis {
namespace {

constexpr double kD = 0.002;  // particle diameter, m

// Four particle contacts with l / d = 0.01, 0.025, 0.03, 0.055 and
// A / d^2 = 1e-4, 2e-4, 3e-4, 6e-4, and one wall contact with l / d = 0.5.
std::vector<ContactSample> hand_made_contacts() {
  return {{0, 1, 0.010 * kD, 1e-4 * kD * kD},
          {1, 2, 0.025 * kD, 2e-4 * kD * kD},
          {2, 3, 0.030 * kD, 3e-4 * kD * kD},
          {0, 3, 0.055 * kD, 6e-4 * kD * kD},
          {2, -1, 0.500 * kD, 9e-4 * kD * kD}};
}

TEST(ContactStatistics, MeanAndSpreadInParticleDiameters) {
  const ContactStatistics s = contact_statistics(hand_made_contacts(), kD);
  EXPECT_EQ(s.length.count, 4);
  EXPECT_NEAR(s.length.mean, 0.03, 1e-12);
  // deviations -0.02, -0.005, 0, 0.025: variance (4 + 0.25 + 0 + 6.25) e-4 / 4
  EXPECT_NEAR(s.length.std_dev, std::sqrt(10.5e-4 / 4), 1e-12);
  EXPECT_NEAR(s.length.median, 0.0275, 1e-12);
  EXPECT_NEAR(s.length.max, 0.055, 1e-12);
  EXPECT_NEAR(s.area.mean, 3e-4, 1e-15);
  EXPECT_NEAR(s.area.max, 6e-4, 1e-15);
}

TEST(ContactStatistics, HistogramCountsTheContactsPerLengthBin) {
  ContactStatsOptions o;
  o.bins = 3;  // [0, 0.055] in bins of 0.01833 d
  const ContactStatistics s = contact_statistics(hand_made_contacts(), kD, o);
  const Histogram& h = s.length_histogram;
  ASSERT_EQ(h.size(), 3);
  EXPECT_NEAR(h.width, 0.055 / 3, 1e-12);
  EXPECT_EQ(h.count, (std::vector<long long>{1, 2, 1}));  // the largest value is in the last bin
  EXPECT_EQ(h.underflow + h.overflow, 0);
  double integral = 0.0;
  for (int k = 0; k < h.size(); ++k) integral += h.density(k) * h.width;
  EXPECT_NEAR(integral, 1.0, 1e-12);
  EXPECT_NEAR(h.density(1), 2.0 / (4 * h.width), 1e-9);
}

TEST(ContactStatistics, WallContactsCountOnlyWhenAsked) {
  ContactStatsOptions o;
  o.include_wall_contacts = true;
  const ContactStatistics s = contact_statistics(hand_made_contacts(), kD, o);
  EXPECT_EQ(s.length.count, 5);
  EXPECT_NEAR(s.length.mean, (0.12 + 0.5) / 5, 1e-12);
}

TEST(ContactStatistics, ContactsOfUnselectedParticlesAreLeftOut) {
  ContactStatsOptions o;
  const std::vector<unsigned char> include = {1, 1, 1, 0};  // particle 3 left out
  o.include = include;
  const ContactStatistics s = contact_statistics(hand_made_contacts(), kD, o);
  EXPECT_EQ(s.length.count, 2);
  EXPECT_NEAR(s.length.mean, (0.010 + 0.025) / 2, 1e-12);
  EXPECT_THROW(contact_statistics(hand_made_contacts(), 0.0), std::invalid_argument);
}

// Six particles, labels A A B C none C:
//   contacts (0,1) (0,2) (1,2) (2,3) (3,4), walls at 0 and 3; particle 5 a rattler.
//   z with walls:    3 2 3 3 1 0
//   z without walls: 2 2 3 2 1 0
struct CoordinationFixture : ::testing::Test {
  std::vector<int> labels = {kRegionA, kRegionA, kRegionB, kRegionC, kRegionNone, kRegionC};
  std::vector<ContactSample> contacts = {{0, 1, 0, 0},  {0, 2, 0, 0}, {1, 2, 0, 0}, {2, 3, 0, 0},
                                         {3, 4, 0, 0},  {0, -1, 0, 0}, {3, -3, 0, 0}};
};

TEST_F(CoordinationFixture, ContactsPerParticleCountBothEndsAndWalls) {
  EXPECT_EQ(contacts_per_particle(6, contacts), (std::vector<int>{3, 2, 3, 3, 1, 0}));
  EXPECT_EQ(contacts_per_particle(6, contacts, false), (std::vector<int>{2, 2, 3, 2, 1, 0}));
}

TEST_F(CoordinationFixture, AContactNamingAParticleThatIsNotThereIsRefused) {
  try {
    contacts.push_back({2, 6, 0, 0});
    contacts_per_particle(6, contacts);
    FAIL() << "a contact with particle 6 of 6 was counted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("names particle 6; expected an index below the 6 particles"),
              std::string::npos) << e.what();
  }
}

TEST_F(CoordinationFixture, MeanPerRegionAndOverABC) {
  const CoordinationStatistics s = coordination_statistics(labels, contacts);
  EXPECT_EQ(s.A.particles, 2);
  EXPECT_DOUBLE_EQ(s.A.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.B.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.C.mean, 1.5);
  EXPECT_DOUBLE_EQ(s.C.rattler_fraction, 0.5);
  EXPECT_EQ(s.all.particles, 5);  // particle 4 is in no region
  EXPECT_DOUBLE_EQ(s.all.mean, (3 + 2 + 3 + 3 + 0) / 5.0);
  EXPECT_EQ(s.all.distribution, (std::vector<long long>{1, 0, 1, 3}));
  const CoordinationStatistics n = coordination_statistics(labels, contacts, false);
  EXPECT_DOUBLE_EQ(n.all.mean, (2 + 2 + 3 + 2 + 0) / 5.0);
  EXPECT_EQ(n.all.distribution, (std::vector<long long>{1, 0, 3, 1}));
}

TEST(Histogram, ValuesOutsideTheRangeAreCountedApart) {
  const std::vector<double> v = {-1.0, 0.0, 0.5, 1.0, 2.0, std::nan("")};
  const Histogram h = make_histogram(v, 0.0, 1.0, 2);
  EXPECT_EQ(h.count, (std::vector<long long>{1, 2}));
  EXPECT_EQ(h.underflow, 1);
  EXPECT_EQ(h.overflow, 1);
  EXPECT_THROW(make_histogram(v, 1.0, 1.0, 2), std::invalid_argument);
}

TEST(ContactSamples, WorldListsAreMergedWithTheWallEncoding) {
  ContactList pp, pw;
  Contact c;
  c.i = 0;
  c.j = 2;
  ContactDetail d;
  d.contact_length = 1e-5;
  d.overlap_area = 2e-9;
  pp.items.push_back(c);
  pp.details.push_back(d);
  c.i = 1;
  c.j = 0;  // wall 0
  pw.items.push_back(c);
  pw.details.push_back(d);
  // Lists with recorded details need no particles or walls.
  const std::vector<ContactSample> s = contact_samples(Particles(), {}, pp, pw);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].j, 2);
  EXPECT_FALSE(s[0].with_wall());
  EXPECT_EQ(s[1].j, -1);
  EXPECT_TRUE(s[1].with_wall());
  EXPECT_DOUBLE_EQ(s[1].contact_length, 1e-5);
  EXPECT_EQ(contact_pairs(pp), (std::vector<Pair>{{0, 2}}));
  EXPECT_EQ(contact_pairs(Span<ContactSample>(s)), (std::vector<Pair>{{0, 2}}));
}

}  // namespace
}  // namespace polygran::analysis
