#include "io/vtk_series.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUtilities.h>
#include <vtkZLibDataCompressor.h>
#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "core/world.h"
#include "io/atomic_file.h"

namespace polygran {

namespace fs = std::filesystem;

namespace {

// VTK's zlib compressor calls compress2() for every block of every array,
// which allocates and frees the ~270 kB deflate state each time; glibc then
// returns that memory to the system and faults it back in, and on a virtual
// machine that made a frame of a few dozen particles cost ~50 ms. This one
// keeps one deflate stream and resets it per block: the same zlib streams
// (compress2 is deflateInit + deflate + deflateEnd), without the churn. It
// declares no VTK type of its own, so the files name the standard
// "vtkZLibDataCompressor", which every VTK reader decompresses. With
// `run_length` it uses zlib's Z_RLE strategy (matches of distance one only),
// which on floating-point coordinates is about twice as fast as level 1 for
// ~6% more bytes (~15% more on a whole frame, whose consecutive connectivity
// it does not shorten); the stream format is the same.
class PersistentZLibCompressor : public vtkZLibDataCompressor {
 public:
  static PersistentZLibCompressor* New() {
    auto* c = new PersistentZLibCompressor;
    c->InitializeObjectBase();
    return c;
  }
  void set_run_length(bool on) {
    if (on != run_length_ && ready_) {
      deflateEnd(&stream_);
      ready_ = false;
    }
    run_length_ = on;
  }

 protected:
  PersistentZLibCompressor() = default;
  ~PersistentZLibCompressor() override {
    if (ready_) deflateEnd(&stream_);
  }

  size_t CompressBuffer(unsigned char const* in, size_t in_size, unsigned char* out,
                        size_t space) override {
    if (in_size > 0x7fffffffu || space > 0x7fffffffu)
      return vtkZLibDataCompressor::CompressBuffer(in, in_size, out, space);
    if (ready_ && level_ != CompressionLevel) {
      deflateEnd(&stream_);
      ready_ = false;
    }
    if (!ready_) {
      std::memset(&stream_, 0, sizeof stream_);
      if (deflateInit2(&stream_, CompressionLevel, Z_DEFLATED, MAX_WBITS, 8,
                       run_length_ ? Z_RLE : Z_DEFAULT_STRATEGY) != Z_OK)
        return 0;
      level_ = CompressionLevel;
      ready_ = true;
    } else if (deflateReset(&stream_) != Z_OK) {
      return 0;
    }
    stream_.next_in = const_cast<Bytef*>(in);
    stream_.avail_in = static_cast<uInt>(in_size);
    stream_.next_out = out;
    stream_.avail_out = static_cast<uInt>(space);
    if (deflate(&stream_, Z_FINISH) != Z_STREAM_END) return 0;  // the writer reports it
    return space - stream_.avail_out;
  }

 private:
  z_stream stream_{};
  int level_ = -1;
  bool ready_ = false;
  bool run_length_ = false;
};

const char* const kPartNames[3] = {"particles", "contacts", "walls"};

// Cell arrays of part 0 that extras may not replace.
const std::set<std::string> kParticleArrays = {
    "id", "layer", "corners", "radius", "velocity", "angular_velocity",
    "contacts", "kinetic_energy", "center"};

// The frame number of a file name `PART_NNNNNN.vtp` (or `.vtp.tmp`), or -1.
int frame_number_of(const std::string& name, bool* is_tmp) {
  for (const char* part : kPartNames) {
    const std::string prefix = std::string(part) + "_";
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    std::size_t k = prefix.size();
    const std::size_t digits = k;
    while (k < name.size() && name[k] >= '0' && name[k] <= '9') ++k;
    if (k - digits < 6) return -1;
    const std::string rest = name.substr(k);
    if (rest != ".vtp" && rest != ".vtp.tmp") return -1;
    if (is_tmp) *is_tmp = rest == ".vtp.tmp";
    return std::atoi(name.substr(digits, k - digits).c_str());
  }
  return -1;
}

// Removes frame files numbered `first` or more, and every temporary frame file.
void remove_frames_from(const fs::path& frames_dir, int first) {
  std::error_code ec;
  if (!fs::is_directory(frames_dir, ec)) return;
  std::vector<fs::path> doomed;
  for (const fs::directory_entry& e : fs::directory_iterator(frames_dir)) {
    bool tmp = false;
    const int k = frame_number_of(e.path().filename().string(), &tmp);
    if (k < 0) continue;
    if (tmp || k >= first) doomed.push_back(e.path());
  }
  for (const fs::path& p : doomed) {
    fs::remove(p, ec);
    if (ec)
      throw std::runtime_error("cannot remove superseded frame file '" + p.string() +
                               "': " + ec.message());
  }
}

// vtkErrorCode::GetStringFromErrorCode lives in VTK::CommonMisc, which sim/
// does not link; the codes themselves are in the header.
std::string describe_vtk_error(unsigned long code) {
  switch (code) {
    case vtkErrorCode::FileNotFoundError: return "file not found";
    case vtkErrorCode::CannotOpenFileError: return "cannot open the file";
    case vtkErrorCode::PrematureEndOfFileError: return "premature end of file";
    case vtkErrorCode::FileFormatError: return "file format error";
    case vtkErrorCode::NoFileNameError: return "no file name";
    case vtkErrorCode::OutOfDiskSpaceError: return "out of disk space";
    default:
      // Below vtkErrorCode's own range VTK passes on the system's errno
      // (28, ENOSPC, on a full disk).
      if (code > 0 && code < vtkErrorCode::FirstVTKErrorCode) return std::strerror(static_cast<int>(code));
      return "VTK error code " + std::to_string(code);
  }
}

std::string format_double(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

template <class ArrayT>
vtkSmartPointer<ArrayT> make_array(const char* name, int components, vtkIdType tuples) {
  auto a = vtkSmartPointer<ArrayT>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(tuples);
  return a;
}

void add_field_data(vtkFieldData* fd, const World& world, int frame, const FrameExtras& extras) {
  auto scalar = [&](const char* name, double v) {
    auto a = make_array<vtkDoubleArray>(name, 1, 1);
    a->SetValue(0, v);
    fd->AddArray(a);
  };
  scalar("TimeValue", world.time());
  {
    auto a = make_array<vtkTypeInt64Array>("step", 1, 1);
    a->SetValue(0, world.step_count());
    fd->AddArray(a);
  }
  const ContactLaw& law = world.settings().law;
  scalar("k_coh", law.k_coh);
  scalar("youngs_modulus", law.youngs_modulus);
  scalar("dt", world.settings().dt);
  scalar("mu", law.mu);
  {
    auto a = make_array<vtkIntArray>("frame", 1, 1);
    a->SetValue(0, frame);
    fd->AddArray(a);
  }
  for (const auto& [name, value] : extras.field_values) {
    if (fd->GetAbstractArray(name.c_str()))
      throw std::invalid_argument("extra field value '" + name + "' has a reserved name");
    scalar(name.c_str(), value);
  }
}

void set_points(vtkPolyData* pd, const std::vector<Vec2>& xy) {
  auto coords = make_array<vtkDoubleArray>("Points", 3, static_cast<vtkIdType>(xy.size()));
  double* c = coords->GetPointer(0);
  for (std::size_t k = 0; k < xy.size(); ++k) {
    c[3 * k] = xy[k].x();
    c[3 * k + 1] = xy[k].y();
    c[3 * k + 2] = 0.0;
  }
  vtkNew<vtkPoints> points;
  points->SetData(coords);
  pd->SetPoints(points);
}

// Cells whose points are consecutive: cell c has points [offset[c], offset[c+1]).
vtkSmartPointer<vtkCellArray> consecutive_cells(const std::vector<vtkIdType>& offsets) {
  auto off = vtkSmartPointer<vtkIdTypeArray>::New();
  off->SetNumberOfTuples(static_cast<vtkIdType>(offsets.size()));
  std::copy(offsets.begin(), offsets.end(), off->GetPointer(0));
  auto conn = vtkSmartPointer<vtkIdTypeArray>::New();
  const vtkIdType n = offsets.back();
  conn->SetNumberOfTuples(n);
  vtkIdType* p = conn->GetPointer(0);
  for (vtkIdType k = 0; k < n; ++k) p[k] = k;
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(off, conn);
  return cells;
}

vtkSmartPointer<vtkPolyData> particles_part(const World& world, const FrameExtras& extras) {
  const Particles& p = world.particles();
  const ParticleInfo& info = world.info();
  const int n = p.size();
  std::vector<Vec2> corners;
  std::vector<vtkIdType> offsets(n + 1, 0);
  corners.reserve(p.world_corners.size());
  for (int k = 0; k < n; ++k) {
    const int b = p.corner_begin[k], m = p.corner_count[k];
    corners.insert(corners.end(), p.world_corners.begin() + b, p.world_corners.begin() + b + m);
    offsets[k + 1] = offsets[k] + m;
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  set_points(pd, corners);
  pd->SetPolys(consecutive_cells(offsets));

  // Contacts per particle: as i, as j, and with walls.
  std::vector<int> contacts(n, 0);
  for (const Contact& c : world.contacts().items) {
    ++contacts[c.i];
    ++contacts[c.j];
  }
  for (const Contact& c : world.wall_contacts().items) ++contacts[c.i];

  auto id = make_array<vtkIntArray>("id", 1, n);
  auto layer = make_array<vtkIntArray>("layer", 1, n);
  auto ncorners = make_array<vtkIntArray>("corners", 1, n);
  auto radius = make_array<vtkDoubleArray>("radius", 1, n);
  auto velocity = make_array<vtkDoubleArray>("velocity", 3, n);
  auto omega = make_array<vtkDoubleArray>("angular_velocity", 1, n);
  auto ncontacts = make_array<vtkIntArray>("contacts", 1, n);
  auto energy = make_array<vtkDoubleArray>("kinetic_energy", 1, n);
  auto center = make_array<vtkDoubleArray>("center", 3, n);
  for (int k = 0; k < n; ++k) {
    id->SetValue(k, info.id[k]);
    layer->SetValue(k, info.layer[k]);
    ncorners->SetValue(k, p.corner_count[k]);
    radius->SetValue(k, p.radius[k]);
    const double v[3] = {p.velocity[k].x(), p.velocity[k].y(), 0.0};
    velocity->SetTypedTuple(k, v);
    omega->SetValue(k, p.angular_velocity[k]);
    ncontacts->SetValue(k, contacts[k]);
    energy->SetValue(k, 0.5 * p.mass[k] * p.velocity[k].squaredNorm() +
                            0.5 * p.inertia[k] * p.angular_velocity[k] * p.angular_velocity[k]);
    const double x[3] = {p.position[k].x(), p.position[k].y(), 0.0};
    center->SetTypedTuple(k, x);
  }
  vtkCellData* cd = pd->GetCellData();
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{
           id, layer, ncorners, radius, velocity, omega, ncontacts, energy, center})
    cd->AddArray(a);

  std::set<std::string> seen;
  for (const ExtraArray& e : extras.particle_arrays) {
    if (kParticleArrays.count(e.name) || !seen.insert(e.name).second)
      throw std::invalid_argument("extra particle array '" + e.name +
                                  "': the name is reserved or given twice");
    if (e.components < 1 || (e.ints == nullptr) == (e.reals == nullptr))
      throw std::invalid_argument("extra particle array '" + e.name +
                                  "': give either Int32 or Float64 values and components >= 1");
    const std::size_t expected = static_cast<std::size_t>(n) * e.components;
    if (e.size != expected)
      throw std::invalid_argument("extra particle array '" + e.name + "': " +
                                  std::to_string(e.size) + " values, expected " +
                                  std::to_string(expected) + " (" + std::to_string(n) +
                                  " particles x " + std::to_string(e.components) + ")");
    if (e.ints) {
      auto a = make_array<vtkIntArray>(e.name.c_str(), e.components, n);
      std::copy(e.ints, e.ints + expected, a->GetPointer(0));
      cd->AddArray(a);
    } else {
      auto a = make_array<vtkDoubleArray>(e.name.c_str(), e.components, n);
      std::copy(e.reals, e.reals + expected, a->GetPointer(0));
      cd->AddArray(a);
    }
  }
  return pd;
}

vtkSmartPointer<vtkPolyData> contacts_part(const World& world) {
  const ParticleInfo& info = world.info();
  const std::vector<Contact>& pc = world.contacts().items;
  const std::vector<Contact>& wc = world.wall_contacts().items;
  const std::vector<ContactDetail>& pc_details = world.contacts().required_details("frame output");
  const std::vector<ContactDetail>& wc_details = world.wall_contacts().required_details("frame output");
  const int n = static_cast<int>(pc.size() + wc.size());
  std::vector<Vec2> ends;
  ends.reserve(2 * n);
  std::vector<vtkIdType> offsets(n + 1);
  for (int c = 0; c <= n; ++c) offsets[c] = 2 * c;

  auto i = make_array<vtkIntArray>("i", 1, n);
  auto j = make_array<vtkIntArray>("j", 1, n);
  auto fn = make_array<vtkDoubleArray>("normal_force", 1, n);
  auto fc = make_array<vtkDoubleArray>("cohesive_force", 1, n);
  auto ft = make_array<vtkDoubleArray>("tangential_force", 1, n);
  auto length = make_array<vtkDoubleArray>("contact_length", 1, n);
  auto area = make_array<vtkDoubleArray>("overlap_area", 1, n);
  auto sliding = make_array<vtkIntArray>("sliding", 1, n);
  auto normal = make_array<vtkDoubleArray>("normal", 3, n);
  auto age = make_array<vtkDoubleArray>("age", 1, n);
  const double now = world.time();
  int k = 0;
  auto put = [&](const Contact& c, const ContactDetail& d, int j_value) {
    ends.push_back(d.s1);
    ends.push_back(d.s2);
    i->SetValue(k, info.id[c.i]);
    j->SetValue(k, j_value);
    fn->SetValue(k, d.normal_force);
    fc->SetValue(k, d.cohesive_force);
    ft->SetValue(k, d.tangential_force);
    length->SetValue(k, d.contact_length);
    area->SetValue(k, d.overlap_area);
    sliding->SetValue(k, d.sliding ? 1 : 0);
    const double nv[3] = {d.normal.x(), d.normal.y(), 0.0};
    normal->SetTypedTuple(k, nv);
    age->SetValue(k, now - c.start_time);
    ++k;
  };
  for (std::size_t c = 0; c < pc.size(); ++c) put(pc[c], pc_details[c], info.id[pc[c].j]);
  for (std::size_t c = 0; c < wc.size(); ++c) put(wc[c], wc_details[c], -1 - wc[c].j);

  auto pd = vtkSmartPointer<vtkPolyData>::New();
  set_points(pd, ends);
  pd->SetLines(consecutive_cells(offsets));
  vtkCellData* cd = pd->GetCellData();
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{
           i, j, fn, fc, ft, length, area, sliding, normal, age})
    cd->AddArray(a);
  return pd;
}

vtkSmartPointer<vtkPolyData> walls_part(const World& world) {
  const std::vector<Wall>& walls = world.walls();
  const int n = static_cast<int>(walls.size());
  std::vector<Vec2> corners;
  std::vector<vtkIdType> offsets(n + 1, 0);
  for (int w = 0; w < n; ++w) {
    corners.insert(corners.end(), walls[w].corners.begin(), walls[w].corners.end());
    offsets[w + 1] = offsets[w] + static_cast<vtkIdType>(walls[w].corners.size());
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  set_points(pd, corners);
  pd->SetPolys(consecutive_cells(offsets));
  auto index = make_array<vtkIntArray>("wall", 1, n);
  auto active = make_array<vtkIntArray>("active", 1, n);
  auto names = vtkSmartPointer<vtkStringArray>::New();
  names->SetName("wall_names");
  names->SetNumberOfValues(n);
  for (int w = 0; w < n; ++w) {
    index->SetValue(w, w);
    active->SetValue(w, walls[w].active ? 1 : 0);
    names->SetValue(w, walls[w].name);
  }
  pd->GetCellData()->AddArray(index);
  pd->GetCellData()->AddArray(active);
  pd->GetFieldData()->AddArray(names);
  return pd;
}

// `text` as one number of type T, XML white space around it and a leading
// '+' allowed (std::from_chars takes neither).
template <class T>
bool parse_whole(const char* text, T& value) {
  const char* begin = text;
  const char* end = text + std::strlen(text);
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (begin < end && space(*begin)) ++begin;
  while (end > begin && space(end[-1])) --end;
  if (begin < end && *begin == '+' && ++begin < end && *begin == '-') return false;
  const auto [stop, error] = std::from_chars(begin, end, value);
  return error == std::errc() && stop == end && begin < end;
}

}  // namespace

struct VtkSeries::Writers {
  vtkNew<vtkXMLPolyDataWriter> writer;
  vtkSmartPointer<PersistentZLibCompressor> compressor =
      vtkSmartPointer<PersistentZLibCompressor>::Take(PersistentZLibCompressor::New());
};

std::vector<PvdEntry> read_pvd(const fs::path& pvd) {
  std::error_code ec;
  if (!fs::exists(pvd, ec))
    throw std::runtime_error("VTK collection '" + pvd.string() + "' does not exist");
  vtkSmartPointer<vtkXMLDataElement> root;
  {
    // The parser's own report of a malformed file (a log line in colour) is
    // left out: the message below names the file and what was expected.
    const int shown = vtkObject::GetGlobalWarningDisplay();
    vtkObject::GlobalWarningDisplayOff();
    root.TakeReference(vtkXMLUtilities::ReadElementFromFile(pvd.c_str()));
    vtkObject::SetGlobalWarningDisplay(shown);
  }
  if (!root)
    throw std::runtime_error("VTK collection '" + pvd.string() + "' is not well-formed XML");
  const char* type = root->GetAttribute("type");
  if (std::strcmp(root->GetName(), "VTKFile") != 0 || !type || std::strcmp(type, "Collection") != 0)
    throw std::runtime_error("'" + pvd.string() + "': found root element <" +
                             std::string(root->GetName()) + " type=\"" + (type ? type : "") +
                             "\">, expected <VTKFile type=\"Collection\">");
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  if (!collection)
    throw std::runtime_error("'" + pvd.string() + "': no <Collection> element");
  std::vector<PvdEntry> entries;
  for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
    vtkXMLDataElement* e = collection->GetNestedElement(k);
    if (std::strcmp(e->GetName(), "DataSet") != 0) continue;
    const char* t = e->GetAttribute("timestep");
    const char* part = e->GetAttribute("part");
    const char* file = e->GetAttribute("file");
    if (!file || !t)
      throw std::runtime_error("'" + pvd.string() + "': DataSet entry " + std::to_string(k) + " has no " +
                               (file ? "timestep" : "file") + " attribute");
    // The whole attribute must be the number (spaces around it and a '+'
    // aside): a damaged time read as 0 would be written back by the next
    // resume and fold frames in ParaView.
    auto where = [&] {
      return "'" + pvd.string() + "': DataSet entry " + std::to_string(k) + " (file '" + file + "') has ";
    };
    PvdEntry entry;
    if (!parse_whole(t, entry.timestep) || !std::isfinite(entry.timestep))
      throw std::runtime_error(where() + "timestep=\"" + t + "\", expected a finite number (the time in s)");
    if (part && (!parse_whole(part, entry.part) || entry.part < 0))
      throw std::runtime_error(where() + "part=\"" + part + "\", expected a non-negative integer");
    entry.file = file;
    entries.push_back(std::move(entry));
  }
  return entries;
}

VtkSeries::VtkSeries(fs::path run_dir, VtkSeriesOptions options)
    : run_dir_(std::move(run_dir)), options_(options), writers_(std::make_unique<Writers>()) {
  vtkXMLPolyDataWriter* w = writers_->writer;
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  writers_->compressor->set_run_length(options_.run_length);
  w->SetCompressor(writers_->compressor);
  w->SetCompressionLevel(options_.compression_level);
  w->SetHeaderTypeToUInt64();
  w->SetIdTypeToInt32();  // connectivity and offsets as Int32: half the bytes to compress
  w->SetByteOrderToLittleEndian();
}

VtkSeries::VtkSeries(VtkSeries&&) noexcept = default;
VtkSeries& VtkSeries::operator=(VtkSeries&&) noexcept = default;
VtkSeries::~VtkSeries() = default;

std::string VtkSeries::frame_file(int part, int frame) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "frames/%s_%06d.vtp", kPartNames[part], frame);
  return buf;
}

fs::path VtkSeries::frame_path(int part, int frame) const {
  return run_dir_ / frame_file(part, frame);
}

VtkSeries VtkSeries::create(const fs::path& run_dir, VtkSeriesOptions options) {
  std::error_code ec;
  fs::create_directories(run_dir / "frames", ec);
  if (ec)
    throw std::runtime_error("cannot create the frame folder '" + (run_dir / "frames").string() +
                             "': " + ec.message());
  VtkSeries series(run_dir, options);
  // The empty collection first, so that no moment lists files of the old series.
  series.write_pvd();
  remove_frames_from(run_dir / "frames", 0);
  return series;
}

VtkSeries VtkSeries::resume(const fs::path& run_dir, int frames, VtkSeriesOptions options) {
  VtkSeries series(run_dir, options);
  const fs::path pvd = series.pvd_path();
  std::error_code ec;
  if (frames == 0 && !fs::exists(pvd, ec)) {
    fs::create_directories(run_dir / "frames", ec);
    series.write_pvd();
    remove_frames_from(run_dir / "frames", 0);
    return series;
  }
  int listed = 0;
  series.times_ = series.checked_times(frames, true, listed);
  // Drop the superseded frames from the list before deleting their files.
  if (listed != series.frame_count()) series.write_pvd();
  remove_frames_from(run_dir / "frames", series.frame_count());
  return series;
}

VtkSeries VtkSeries::open(const fs::path& run_dir, VtkSeriesOptions options) {
  VtkSeries series(run_dir, options);
  int listed = 0;
  series.times_ = series.checked_times(-1, false, listed);
  series.read_only_ = true;
  return series;
}

std::vector<double> VtkSeries::checked_times(int frames, bool files_present, int& listed) const {
  const fs::path pvd = pvd_path();
  std::error_code ec;
  const std::vector<PvdEntry> entries = read_pvd(pvd);
  if (entries.size() % 3 != 0)
    throw std::runtime_error("'" + pvd.string() + "': " + std::to_string(entries.size()) +
                             " DataSet entries, expected three per frame");
  listed = static_cast<int>(entries.size() / 3);
  if (frames < 0) frames = listed;
  if (listed < frames)
    throw std::runtime_error("'" + pvd.string() + "' lists " + std::to_string(listed) +
                             " frames, expected at least the " + std::to_string(frames) +
                             " frames the checkpoint recorded");
  std::vector<double> times;
  for (int k = 0; k < frames; ++k) {
    for (int part = 0; part < 3; ++part) {
      const PvdEntry& e = entries[3 * k + part];
      const std::string expected = frame_file(part, k);
      if (e.part != part || e.file != expected || e.timestep != entries[3 * k].timestep)
        throw std::runtime_error("'" + pvd.string() + "': entry " + std::to_string(3 * k + part) +
                                 " is part " + std::to_string(e.part) + " file '" + e.file + "' at timestep " +
                                 format_double(e.timestep) + ", expected part " + std::to_string(part) +
                                 " file '" + expected + "' at its frame's timestep " +
                                 format_double(entries[3 * k].timestep));
      if (files_present && !fs::exists(run_dir_ / e.file, ec))
        throw std::runtime_error("frame file '" + (run_dir_ / e.file).string() +
                                 "', listed in '" + pvd.string() + "', is missing");
    }
    times.push_back(entries[3 * k].timestep);
  }
  return times;
}

void VtkSeries::write_pvd() const {
  std::ostringstream os;
  os << "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        "  <Collection>\n";
  for (int k = 0; k < frame_count(); ++k) {
    const std::string t = format_double(times_[k]);
    for (int part = 0; part < 3; ++part)
      os << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"" << part << "\" file=\""
         << frame_file(part, k) << "\"/>\n";
  }
  os << "  </Collection>\n</VTKFile>\n";
  write_file_atomically(pvd_path(), os.str(), options_.durable);
}

int VtkSeries::write_frame(const World& world, const FrameExtras& extras) {
  if (read_only_)
    throw std::logic_error("'" + pvd_path().string() +
                           "': this series was opened for reading; expected VtkSeries::create or "
                           "VtkSeries::resume to write frames");
  const int frame = frame_count();
  vtkSmartPointer<vtkPolyData> parts[3] = {particles_part(world, extras), contacts_part(world),
                                           walls_part(world)};
  for (vtkPolyData* pd : parts) add_field_data(pd->GetFieldData(), world, frame, extras);
  vtkXMLPolyDataWriter* w = writers_->writer;
  fs::path finals[3], tmps[3];
  for (int part = 0; part < 3; ++part) {
    finals[part] = frame_path(part, frame);
    tmps[part] = temporary_path(finals[part]);
    w->SetFileName(tmps[part].c_str());
    w->SetInputData(parts[part]);
    if (w->Write() != 1 || w->GetErrorCode() != vtkErrorCode::NoError) {
      const unsigned long code = w->GetErrorCode();
      w->SetInputData(nullptr);
      for (int written = 0; written <= part; ++written) {  // nothing half-written is left
        std::error_code ignored;
        fs::remove(tmps[written], ignored);
      }
      throw std::runtime_error("cannot write frame file '" + tmps[part].string() +
                               "': " + describe_vtk_error(code));
    }
  }
  w->SetInputData(nullptr);
  for (int part = 0; part < 3; ++part) commit_file(tmps[part], finals[part], options_.durable);
  times_.push_back(world.time());
  try {
    write_pvd();
  } catch (...) {
    times_.pop_back();
    throw;
  }
  return frame;
}

}  // namespace polygran
