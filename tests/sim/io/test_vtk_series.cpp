// The VTK time series read back with VTK's own readers equals the state it
// was written from, and the series continues correctly after a restart.
#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/world.h"
#include "io/vtk_series.h"
#include "io_test_util.h"
#include "pile_scene.h"
#include "../../support/scratch_dir.h"

namespace polygran {
namespace {

[[maybe_unused]] ::testing::Environment* const remove_scratch =
    ::testing::AddGlobalTestEnvironment(new testing::RemoveScratchRootOnSuccess(test::scratch_root()));

using test::cell_array;
using test::field_value;
using test::ListedDataSet;
using test::parse_pvd;
using test::read_vtp;
using test::scratch_dir;
namespace fs = std::filesystem;

// The point of cell c, vertex m.
Vec2 cell_point(vtkPolyData* pd, vtkIdType c, int m, int* n_points) {
  vtkNew<vtkIdList> ids;
  pd->GetCellPoints(c, ids);
  *n_points = static_cast<int>(ids->GetNumberOfIds());
  double x[3];
  pd->GetPoint(ids->GetId(m), x);
  EXPECT_EQ(x[2], 0.0);
  return Vec2(x[0], x[1]);
}

void expect_field_data(vtkPolyData* pd, const World& w, int frame, const char* part) {
  SCOPED_TRACE(part);
  EXPECT_EQ(field_value(pd, "TimeValue"), w.time());
  vtkDataArray* step = vtkDataArray::SafeDownCast(pd->GetFieldData()->GetAbstractArray("step"));
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->GetDataType(), VTK_LONG_LONG) << "step must be Int64";
  EXPECT_EQ(static_cast<std::int64_t>(step->GetComponent(0, 0)), w.step_count());
  EXPECT_EQ(field_value(pd, "k_coh"), w.settings().law.k_coh);
  EXPECT_EQ(field_value(pd, "youngs_modulus"), w.settings().law.youngs_modulus);
  EXPECT_EQ(field_value(pd, "dt"), w.settings().dt);
  EXPECT_EQ(field_value(pd, "mu"), w.settings().law.mu);
  EXPECT_EQ(field_value(pd, "frame"), frame);
  EXPECT_EQ(field_value(pd, "discharged"), 0.25 * frame);
}

void expect_particles(vtkPolyData* pd, const World& w, const std::vector<std::int32_t>& region,
                      const std::vector<double>& tag) {
  const Particles& p = w.particles();
  const int n = p.size();
  ASSERT_EQ(pd->GetNumberOfCells(), n);
  ASSERT_EQ(pd->GetNumberOfPolys(), n);
  ASSERT_EQ(pd->GetNumberOfPoints(), static_cast<vtkIdType>(p.world_corners.size()));
  std::vector<int> contacts(n, 0);
  for (const Contact& c : w.contacts().items) ++contacts[c.i], ++contacts[c.j];
  for (const Contact& c : w.wall_contacts().items) ++contacts[c.i];
  int with_contacts = 0;
  for (int k = 0; k < n; ++k) {
    int count = 0;
    for (int m = 0; m < p.corner_count[k]; ++m) {
      const Vec2 x = cell_point(pd, k, m, &count);
      ASSERT_EQ(count, p.corner_count[k]);
      ASSERT_EQ(x, p.world_corners[p.corner_begin[k] + m]) << "particle " << k << " corner " << m;
    }
    EXPECT_EQ(cell_array(pd, "id")->GetComponent(k, 0), w.info().id[k]);
    EXPECT_EQ(cell_array(pd, "layer")->GetComponent(k, 0), w.info().layer[k]);
    EXPECT_EQ(cell_array(pd, "corners")->GetComponent(k, 0), p.corner_count[k]);
    EXPECT_EQ(cell_array(pd, "radius")->GetComponent(k, 0), p.radius[k]);
    EXPECT_EQ(cell_array(pd, "velocity")->GetComponent(k, 0), p.velocity[k].x());
    EXPECT_EQ(cell_array(pd, "velocity")->GetComponent(k, 1), p.velocity[k].y());
    EXPECT_EQ(cell_array(pd, "velocity")->GetComponent(k, 2), 0.0);
    EXPECT_EQ(cell_array(pd, "angular_velocity")->GetComponent(k, 0), p.angular_velocity[k]);
    EXPECT_EQ(cell_array(pd, "contacts")->GetComponent(k, 0), contacts[k]);
    with_contacts += contacts[k] > 0;
    const double ke = 0.5 * p.mass[k] * p.velocity[k].squaredNorm() +
                      0.5 * p.inertia[k] * p.angular_velocity[k] * p.angular_velocity[k];
    EXPECT_DOUBLE_EQ(cell_array(pd, "kinetic_energy")->GetComponent(k, 0), ke);
    EXPECT_EQ(cell_array(pd, "center")->GetComponent(k, 0), p.position[k].x());
    EXPECT_EQ(cell_array(pd, "center")->GetComponent(k, 1), p.position[k].y());
    EXPECT_EQ(cell_array(pd, "region")->GetComponent(k, 0), region[k]);
    for (int m = 0; m < 2; ++m)
      EXPECT_EQ(cell_array(pd, "tag")->GetComponent(k, m), tag[2 * k + m]);
  }
  // Types of docs/output-format.md.
  for (const char* name : {"id", "layer", "corners", "contacts", "region"})
    EXPECT_EQ(cell_array(pd, name)->GetDataType(), VTK_INT) << name;
  for (const char* name : {"radius", "velocity", "angular_velocity", "kinetic_energy", "center"})
    EXPECT_EQ(cell_array(pd, name)->GetDataType(), VTK_DOUBLE) << name;
  EXPECT_EQ(cell_array(pd, "velocity")->GetNumberOfComponents(), 3);
  EXPECT_EQ(cell_array(pd, "center")->GetNumberOfComponents(), 3);
  EXPECT_EQ(pd->GetPoints()->GetDataType(), VTK_DOUBLE);
}

void expect_contacts(vtkPolyData* pd, const World& w) {
  std::vector<const Contact*> all;
  std::vector<const ContactDetail*> details;
  std::vector<int> js;
  for (const ContactList* list : {&w.contacts(), &w.wall_contacts()}) {
    ASSERT_TRUE(list->has_details());
    for (std::size_t k = 0; k < list->items.size(); ++k) {
      const Contact& c = list->items[k];
      all.push_back(&c);
      details.push_back(&list->details[k]);
      js.push_back(list == &w.contacts() ? w.info().id[c.j] : -1 - c.j);
    }
  }
  ASSERT_EQ(pd->GetNumberOfCells(), static_cast<vtkIdType>(all.size()));
  ASSERT_EQ(pd->GetNumberOfLines(), static_cast<vtkIdType>(all.size()));
  for (std::size_t k = 0; k < all.size(); ++k) {
    const Contact& c = *all[k];
    const ContactDetail& d = *details[k];
    int count = 0;
    EXPECT_EQ(cell_point(pd, k, 0, &count), d.s1);
    EXPECT_EQ(cell_point(pd, k, 1, &count), d.s2);
    EXPECT_EQ(count, 2);
    EXPECT_EQ(cell_array(pd, "i")->GetComponent(k, 0), w.info().id[c.i]);
    EXPECT_EQ(cell_array(pd, "j")->GetComponent(k, 0), js[k]);
    EXPECT_EQ(cell_array(pd, "normal_force")->GetComponent(k, 0), d.normal_force);
    EXPECT_EQ(cell_array(pd, "cohesive_force")->GetComponent(k, 0), d.cohesive_force);
    EXPECT_EQ(cell_array(pd, "tangential_force")->GetComponent(k, 0), d.tangential_force);
    EXPECT_EQ(cell_array(pd, "contact_length")->GetComponent(k, 0), d.contact_length);
    EXPECT_EQ(cell_array(pd, "overlap_area")->GetComponent(k, 0), d.overlap_area);
    EXPECT_EQ(cell_array(pd, "sliding")->GetComponent(k, 0), d.sliding ? 1 : 0);
    EXPECT_EQ(cell_array(pd, "normal")->GetComponent(k, 0), d.normal.x());
    EXPECT_EQ(cell_array(pd, "normal")->GetComponent(k, 1), d.normal.y());
    EXPECT_EQ(cell_array(pd, "age")->GetComponent(k, 0), w.time() - c.start_time);
  }
  for (const char* name : {"i", "j", "sliding"})
    EXPECT_EQ(cell_array(pd, name)->GetDataType(), VTK_INT) << name;
}

void expect_walls(vtkPolyData* pd, const World& w) {
  const int n = static_cast<int>(w.walls().size());
  ASSERT_EQ(pd->GetNumberOfPolys(), n);
  auto* names = vtkStringArray::SafeDownCast(pd->GetFieldData()->GetAbstractArray("wall_names"));
  ASSERT_NE(names, nullptr);
  ASSERT_EQ(names->GetNumberOfValues(), n);
  for (int k = 0; k < n; ++k) {
    const Wall& wall = w.walls()[k];
    int count = 0;
    for (int m = 0; m < static_cast<int>(wall.corners.size()); ++m) {
      EXPECT_EQ(cell_point(pd, k, m, &count), wall.corners[m]);
      EXPECT_EQ(count, static_cast<int>(wall.corners.size()));
    }
    EXPECT_EQ(cell_array(pd, "wall")->GetComponent(k, 0), k);
    EXPECT_EQ(cell_array(pd, "active")->GetComponent(k, 0), wall.active ? 1 : 0);
    EXPECT_EQ(names->GetValue(k), wall.name);
  }
}

TEST(VtkSeries, EveryFrameReadsBackAsTheStateItWasWrittenFrom) {
  const fs::path dir = scratch_dir();
  World world = test::make_pile({6, 6, 1e4, 2});
  VtkSeries series = VtkSeries::create(dir);
  std::vector<World> written;
  std::vector<std::vector<std::int32_t>> regions;
  std::vector<std::vector<double>> tags;
  const int frames = 5;
  for (int f = 0; f < frames; ++f) {
    if (f > 0)
      for (int s = 0; s < 300; ++s) world.step();
    if (f == 3) world.set_wall_active(2, false);  // the stopper opens
    const int n = world.particles().size();
    std::vector<std::int32_t> region(n);
    std::vector<double> tag(2 * n);
    for (int k = 0; k < n; ++k) {
      region[k] = (k + f) % 4;
      tag[2 * k] = 1.5 * k + f;
      tag[2 * k + 1] = -0.25 * k;
    }
    FrameExtras extras;
    extras.particle_arrays = {ExtraArray::of("region", region), ExtraArray::of("tag", tag, 2)};
    extras.field_values = {{"discharged", 0.25 * f}};
    ASSERT_EQ(series.write_frame(world, extras), f);
    written.push_back(world);
    regions.push_back(region);
    tags.push_back(tag);
  }
  ASSERT_EQ(series.frame_count(), frames);
  // The frames at the end have contacts with walls and between particles.
  ASSERT_GT(written.back().contacts().size(), 10);
  ASSERT_GT(written.back().wall_contacts().size(), 3);

  std::vector<ListedDataSet> listed;
  ASSERT_TRUE(parse_pvd(dir / "series.pvd", listed));
  ASSERT_EQ(listed.size(), 3u * frames);
  for (int f = 0; f < frames; ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    const World& w = written[f];
    vtkSmartPointer<vtkPolyData> parts[3];
    for (int part = 0; part < 3; ++part) {
      const ListedDataSet& d = listed[3 * f + part];
      EXPECT_EQ(d.part, part);
      EXPECT_EQ(d.file, VtkSeries::frame_file(part, f));
      EXPECT_EQ(std::strtod(d.timestep.c_str(), nullptr), w.time()) << "timestep " << d.timestep;
      parts[part] = read_vtp(dir / d.file);
      ASSERT_NE(parts[part], nullptr) << d.file;
      // Binary, zlib-compressed, appended (not base64).
      const std::string bytes = test::slurp(dir / d.file);
      EXPECT_NE(bytes.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
      EXPECT_NE(bytes.find("<AppendedData encoding=\"raw\">"), std::string::npos);
      expect_field_data(parts[part], w, f, d.file.c_str());
    }
    expect_particles(parts[0], w, regions[f], tags[f]);
    expect_contacts(parts[1], w);
    expect_walls(parts[2], w);
  }
  // No temporary file is left behind.
  for (const auto& e : fs::directory_iterator(dir / "frames"))
    EXPECT_EQ(e.path().extension(), ".vtp") << e.path();
  EXPECT_FALSE(fs::exists(dir / "series.pvd.tmp"));
}

TEST(VtkSeries, ResumeDropsTheFramesWrittenAfterTheCheckpointAndContinuesWithoutGap) {
  const fs::path dir = scratch_dir();
  World world = test::make_pile({4, 3, 0.0, 1});
  std::vector<double> times;
  {
    VtkSeries series = VtkSeries::create(dir);
    for (int f = 0; f < 5; ++f) {
      for (int s = 0; s < 50; ++s) world.step();
      series.write_frame(world);
      times.push_back(world.time());
    }
  }
  // A kill in the middle of writing frame 5 leaves temporary files.
  { std::ofstream(dir / "frames" / "particles_000005.vtp.tmp") << "partial"; }

  VtkSeries series = VtkSeries::resume(dir, 3);  // the checkpoint had 3 frames
  EXPECT_EQ(series.frame_count(), 3);
  EXPECT_EQ(series.frame_times(), std::vector<double>(times.begin(), times.begin() + 3));
  std::vector<ListedDataSet> listed;
  ASSERT_TRUE(parse_pvd(dir / "series.pvd", listed));
  EXPECT_EQ(listed.size(), 9u);
  for (int part = 0; part < 3; ++part)
    for (int f = 3; f <= 5; ++f) EXPECT_FALSE(fs::exists(series.frame_path(part, f))) << f;
  EXPECT_FALSE(fs::exists(dir / "frames" / "particles_000005.vtp.tmp"));
  for (int part = 0; part < 3; ++part)
    for (int f = 0; f < 3; ++f) EXPECT_TRUE(fs::exists(series.frame_path(part, f))) << f;

  for (int s = 0; s < 20; ++s) world.step();
  EXPECT_EQ(series.write_frame(world), 3);
  ASSERT_TRUE(parse_pvd(dir / "series.pvd", listed));
  ASSERT_EQ(listed.size(), 12u);
  EXPECT_EQ(listed[9].file, VtkSeries::frame_file(0, 3));
  EXPECT_EQ(std::strtod(listed[11].timestep.c_str(), nullptr), world.time());
  vtkSmartPointer<vtkPolyData> pd = read_vtp(dir / listed[9].file);
  ASSERT_NE(pd, nullptr);
  EXPECT_EQ(field_value(pd, "TimeValue"), world.time());
  EXPECT_EQ(field_value(pd, "frame"), 3);

  // -1 keeps every listed frame.
  VtkSeries again = VtkSeries::resume(dir, -1);
  EXPECT_EQ(again.frame_count(), 4);
}

TEST(VtkSeries, ResumeRefusesASeriesShorterThanTheCheckpoint) {
  const fs::path dir = scratch_dir();
  World world = test::make_pile({3, 2, 0.0, 1});
  {
    VtkSeries series = VtkSeries::create(dir);
    series.write_frame(world);
    series.write_frame(world);
  }
  try {
    VtkSeries::resume(dir, 5);
    FAIL() << "resume accepted a series of 2 frames for a checkpoint of 5";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((dir / "series.pvd").string()), std::string::npos) << m;
    EXPECT_NE(m.find("lists 2 frames"), std::string::npos) << m;
    EXPECT_NE(m.find("5 frames"), std::string::npos) << m;
  }
  fs::remove(dir / "frames" / "walls_000001.vtp");
  try {
    VtkSeries::resume(dir, 2);
    FAIL() << "resume accepted a series with a missing frame file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("walls_000001.vtp"), std::string::npos) << e.what();
  }
  fs::remove(dir / "series.pvd");
  EXPECT_THROW(VtkSeries::resume(dir, 1), std::runtime_error);
}

TEST(VtkSeries, CreateReplacesAnEarlierSeries) {
  const fs::path dir = scratch_dir();
  World world = test::make_pile({3, 2, 0.0, 1});
  {
    VtkSeries series = VtkSeries::create(dir);
    for (int f = 0; f < 3; ++f) series.write_frame(world);
  }
  VtkSeries series = VtkSeries::create(dir);
  EXPECT_EQ(series.frame_count(), 0);
  std::vector<ListedDataSet> listed;
  ASSERT_TRUE(parse_pvd(dir / "series.pvd", listed));
  EXPECT_TRUE(listed.empty());
  EXPECT_TRUE(fs::is_empty(dir / "frames"));
}

TEST(VtkSeries, ExtraArraysOfTheWrongSizeOrAReservedNameAreRefused) {
  const fs::path dir = scratch_dir();
  World world = test::make_pile({3, 2, 0.0, 1});
  VtkSeries series = VtkSeries::create(dir);
  std::vector<std::int32_t> short_region(world.particles().size() - 1, 0);
  FrameExtras extras;
  extras.particle_arrays = {ExtraArray::of("region", short_region)};
  try {
    series.write_frame(world, extras);
    FAIL() << "a region array one short was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 6"), std::string::npos) << e.what();
  }
  std::vector<std::int32_t> ids(world.particles().size(), 0);
  extras.particle_arrays = {ExtraArray::of("id", ids)};
  EXPECT_THROW(series.write_frame(world, extras), std::invalid_argument);
  EXPECT_EQ(series.frame_count(), 0);  // nothing listed after a refused frame
}

TEST(VtkSeries, AFrameOfAStepThatRecordedNoContactDetailsIsRefusedAndWritesNothing) {
  const fs::path dir = scratch_dir();
  World world = test::make_pile({4, 3, 0.0, 1});
  world.record_contact_details(false);
  for (int s = 0; s < 300; ++s) world.step();
  ASSERT_GT(world.contacts().size(), 0);
  VtkSeries series = VtkSeries::create(dir);
  try {
    series.write_frame(world);
    FAIL() << "a frame without the contacts' forces and geometry was written";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("frame output"), std::string::npos) << e.what();
  }
  EXPECT_EQ(series.frame_count(), 0);
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".vtp"), std::string::npos) << entry.path();
  world.record_contact_details(true);
  world.step();
  EXPECT_EQ(series.write_frame(world), 0);
}

TEST(VtkSeries, ReadPvdGivesTheListedFramesExactly) {
  const fs::path dir = scratch_dir();
  World world = test::make_pile({3, 2, 0.0, 1});
  VtkSeries series = VtkSeries::create(dir);
  for (int f = 0; f < 3; ++f) {
    for (int s = 0; s < 7; ++s) world.step();
    series.write_frame(world);
  }
  const std::vector<PvdEntry> entries = read_pvd(series.pvd_path());
  ASSERT_EQ(entries.size(), 9u);
  for (int k = 0; k < 9; ++k) {
    EXPECT_EQ(entries[k].part, k % 3);
    EXPECT_EQ(entries[k].timestep, series.frame_times()[k / 3]);  // %.17g round-trips
  }
  EXPECT_EQ(entries[8].timestep, world.time());
}

// A damaged time or part in a .pvd is refused with the file, the entry and
// what was expected: read as 0 (strtod, atoi), a resume wrote it back and
// ParaView folded the frames onto one time.
struct DamagedAttribute {
  const char* name;
  const char* written;  // the attribute as the series wrote it, e.g. part="1"
  const char* damaged;
  const char* quoted;    // the damaged attribute as the message quotes it
  const char* expected;  // part of the message
};
class PvdAttribute : public ::testing::TestWithParam<DamagedAttribute> {};
TEST_P(PvdAttribute, DamagedIsRefusedNamingTheFileTheEntryAndWhatWasExpected) {
  const DamagedAttribute& a = GetParam();
  const fs::path dir = scratch_dir() / a.name;
  World world = test::make_pile({3, 2, 0.0, 1});
  VtkSeries series = VtkSeries::create(dir);
  for (int f = 0; f < 2; ++f) {
    world.step();
    series.write_frame(world);
  }
  std::string text;
  {
    std::ifstream in(series.pvd_path());
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto at = text.rfind(a.written);  // the last frame's entry
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, std::strlen(a.written), a.damaged);
  std::ofstream(series.pvd_path(), std::ios::trunc) << text;
  try {
    read_pvd(series.pvd_path());
    ADD_FAILURE() << a.damaged << " was read";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(series.pvd_path().string()), std::string::npos) << m;
    // The last of the six entries (two frames of three parts) was damaged.
    EXPECT_NE(m.find("DataSet entry 5 (file 'frames/walls_000001.vtp')"), std::string::npos) << m;
    EXPECT_NE(m.find(a.quoted), std::string::npos) << m;
    EXPECT_NE(m.find(a.expected), std::string::npos) << m;
  }
}
INSTANTIATE_TEST_SUITE_P(
    VtkSeries, PvdAttribute,
    ::testing::Values(
        DamagedAttribute{"letters", "part=\"2\"", "part=\"two\"", "part=\"two\"", "a non-negative integer"},
        DamagedAttribute{"negative_part", "part=\"2\"", "part=\"-2\"", "part=\"-2\"", "a non-negative integer"},
        DamagedAttribute{"time_letters", "timestep=\"", "timestep=\"abc", "timestep=\"abc", "a finite number"},
        DamagedAttribute{"time_trailing", "\" group", "s\" group", "s\", expected", "a finite number"},
        DamagedAttribute{"time_nan", "timestep=\"", "timestep=\"nan", "timestep=\"nan", "a finite number"},
        DamagedAttribute{"time_two_signs", "timestep=\"", "timestep=\"+-", "timestep=\"+-", "a finite number"}),
    [](const auto& info) { return std::string(info.param.name); });

// What strtod and atoi took, and a hand-edited file may hold, is read as the
// number it is: white space around it and a leading '+'.
TEST(VtkSeries, ReadPvdTakesSpacesAroundANumberAndAPlusSign) {
  const fs::path dir = scratch_dir();
  World world = test::make_pile({3, 2, 0.0, 1});
  VtkSeries series = VtkSeries::create(dir);
  world.step();
  series.write_frame(world);
  std::string text;
  {
    std::ifstream in(series.pvd_path());
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto at = text.rfind("part=\"2\"");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, std::strlen("part=\"2\""), "part=\" +2 \"");
  const auto time = text.rfind("timestep=\"");
  ASSERT_NE(time, std::string::npos) << text;
  text.insert(time + std::strlen("timestep=\""), " +");
  std::ofstream(series.pvd_path(), std::ios::trunc) << text;
  const std::vector<PvdEntry> entries = read_pvd(series.pvd_path());
  ASSERT_EQ(entries.size(), 3u);  // one frame of three parts
  EXPECT_EQ(entries[2].part, 2);
  EXPECT_EQ(entries[2].timestep, series.frame_times()[0]);
}

TEST(VtkSeries, EveryCompressionSettingReadsBackExactly) {
  World world = test::make_pile({5, 4, 0.0, 1});
  for (int s = 0; s < 400; ++s) world.step();
  for (const bool rle : {true, false})
    for (const int level : {1, 6, 9}) {
      SCOPED_TRACE(std::string(rle ? "Z_RLE" : "default strategy") + " level " +
                   std::to_string(level));
      const fs::path dir = scratch_dir() / ((rle ? "rle" : "std") + std::to_string(level));
      VtkSeriesOptions options;
      options.run_length = rle;
      options.compression_level = level;
      options.durable = level == 9;
      VtkSeries series = VtkSeries::create(dir, options);
      series.write_frame(world);
      series.write_frame(world);
      vtkSmartPointer<vtkPolyData> pd = read_vtp(series.frame_path(0, 1));
      ASSERT_NE(pd, nullptr);
      const Particles& p = world.particles();
      ASSERT_EQ(pd->GetNumberOfPoints(), static_cast<vtkIdType>(p.world_corners.size()));
      for (vtkIdType k = 0; k < pd->GetNumberOfPoints(); ++k) {
        double x[3];
        pd->GetPoint(k, x);
        ASSERT_EQ(Vec2(x[0], x[1]), p.world_corners[k]) << "point " << k;
      }
      for (int k = 0; k < p.size(); ++k)
        ASSERT_EQ(cell_array(pd, "velocity")->GetComponent(k, 1), p.velocity[k].y());
      vtkSmartPointer<vtkPolyData> contacts = read_vtp(series.frame_path(1, 1));
      ASSERT_NE(contacts, nullptr);
      EXPECT_EQ(contacts->GetNumberOfCells(), world.contacts().size() + world.wall_contacts().size());
    }
}

}  // namespace
}  // namespace polygran
