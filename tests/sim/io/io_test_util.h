// Helpers of the io tests: scratch folders and reading frames back with VTK.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>
#include <vtkCallbackCommand.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUtilities.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace polygran::test {

namespace fs = std::filesystem;

// The scratch root of this test process (removed at the end if every test
// passed, kept for inspection otherwise; see test_vtk_series.cpp).
inline fs::path scratch_root() {
  return fs::temp_directory_path() / ("polygran_io_" + std::to_string(::getpid()));
}

// A fresh folder under scratch_root(), named after the running test.
inline fs::path scratch_dir() {
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(t->test_suite_name()) + "_" + t->name();
  for (char& c : name)
    if (c == '/') c = '_';
  const fs::path dir = scratch_root() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

// A .pvd DataSet entry as read by VTK's XML parser (independently of
// polygran::read_pvd).
struct ListedDataSet {
  std::string timestep;  // as written
  int part = -1;
  std::string file;
};

// Parses a .pvd; fails the test (and returns false) if it does not parse.
inline bool parse_pvd(const fs::path& pvd, std::vector<ListedDataSet>& out) {
  out.clear();
  vtkSmartPointer<vtkXMLDataElement> root;
  root.TakeReference(vtkXMLUtilities::ReadElementFromFile(pvd.c_str()));
  if (!root) {
    ADD_FAILURE() << pvd << " does not parse as XML";
    return false;
  }
  if (std::strcmp(root->GetName(), "VTKFile") != 0 || !root->GetAttribute("type") ||
      std::strcmp(root->GetAttribute("type"), "Collection") != 0) {
    ADD_FAILURE() << pvd << " is not a VTKFile of type Collection";
    return false;
  }
  vtkXMLDataElement* coll = root->FindNestedElementWithName("Collection");
  if (!coll) {
    ADD_FAILURE() << pvd << " has no Collection";
    return false;
  }
  for (int k = 0; k < coll->GetNumberOfNestedElements(); ++k) {
    vtkXMLDataElement* e = coll->GetNestedElement(k);
    ListedDataSet d;
    if (!e->GetAttribute("timestep") || !e->GetAttribute("part") || !e->GetAttribute("file")) {
      ADD_FAILURE() << pvd << ": DataSet " << k << " lacks timestep, part or file";
      return false;
    }
    d.timestep = e->GetAttribute("timestep");
    d.part = std::atoi(e->GetAttribute("part"));
    d.file = e->GetAttribute("file");
    out.push_back(d);
  }
  return true;
}

// Reads a .vtp with vtkXMLPolyDataReader; null if VTK reports an error
// (errors are caught by an observer, so they are counted, not printed).
inline vtkSmartPointer<vtkPolyData> read_vtp(const fs::path& file) {
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  int errors = 0;
  auto observer = vtkSmartPointer<vtkCallbackCommand>::New();
  observer->SetClientData(&errors);
  observer->SetCallback([](vtkObject*, unsigned long, void* count, void*) {
    ++*static_cast<int*>(count);
  });
  reader->AddObserver(vtkCommand::ErrorEvent, observer);
  reader->AddObserver(vtkCommand::WarningEvent, observer);
  reader->SetFileName(file.c_str());
  if (!reader->CanReadFile(file.c_str())) return nullptr;
  reader->Update();
  if (errors != 0 || reader->GetErrorCode() != 0) return nullptr;
  vtkSmartPointer<vtkPolyData> pd = reader->GetOutput();
  return pd;
}

inline double field_value(vtkPolyData* pd, const char* name) {
  vtkDataArray* a = vtkDataArray::SafeDownCast(pd->GetFieldData()->GetAbstractArray(name));
  return a && a->GetNumberOfTuples() == 1 ? a->GetComponent(0, 0) : std::nan("");
}

inline vtkDataArray* cell_array(vtkPolyData* pd, const char* name) {
  return pd->GetCellData()->GetArray(name);
}

}  // namespace polygran::test
