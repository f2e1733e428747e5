#include "image_compare.h"

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <vtkImageData.h>
#include <vtkImageDifference.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>

namespace fs = std::filesystem;

namespace polygran::vis::test {

std::string output_dir() { return POLYGRAN_TEST_OUTPUT_DIR; }
std::string baseline_dir() { return POLYGRAN_BASELINE_DIR; }

static void write_png(vtkImageData* image, const fs::path& path) {
  fs::create_directories(path.parent_path());
  vtkNew<vtkPNGWriter> w;
  w->SetInputData(image);
  w->SetFileName(path.string().c_str());
  w->Write();
}

Comparison compare_with_baseline(const Figure& figure, const std::string& name) {
  return compare_with_baseline(figure, name, baseline_dir(), output_dir());
}

Comparison compare_with_baseline(const Figure& figure, const std::string& name,
                                 const std::string& baselines, const std::string& outputs) {
  Comparison c;
  const fs::path baseline = fs::path(baselines) / (name + ".png");
  const fs::path fresh = fs::path(outputs) / (name + ".png");
  const fs::path diff = fs::path(outputs) / (name + ".diff.png");
  // The images of an earlier failure would tell of a failure that no longer is.
  auto remove_failure_images = [&] {
    std::error_code ec;
    fs::remove(fresh, ec);
    fs::remove(diff, ec);
  };
  const char* update = std::getenv("POLYGRAN_UPDATE_BASELINES");
  if (update != nullptr && std::string(update) == "1") {
    write_png(figure.image, baseline);
    remove_failure_images();
    c.passed = true;
    c.message = "baseline written: " + baseline.string();
    return c;
  }
  if (!fs::exists(baseline)) {
    remove_failure_images();
    write_png(figure.image, fresh);
    c.message = "no baseline " + baseline.string() + "; new image: " + fresh.string() +
                " (look at it, then run with POLYGRAN_UPDATE_BASELINES=1 to adopt it)";
    return c;
  }
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(baseline.string().c_str());
  reader->Update();
  vtkImageData* base = reader->GetOutput();
  const int* bd = base->GetDimensions();
  const int* nd = figure.image->GetDimensions();
  std::ostringstream msg;
  if (bd[0] != nd[0] || bd[1] != nd[1] || base->GetNumberOfScalarComponents() != 3) {
    remove_failure_images();  // no difference image to go with this one
    write_png(figure.image, fresh);
    msg << "size " << nd[0] << "x" << nd[1] << " differs from the baseline's " << bd[0] << "x"
        << bd[1] << " (components " << base->GetNumberOfScalarComponents() << ")\n  baseline: "
        << baseline.string() << "\n  new:      " << fresh.string();
    c.message = msg.str();
    return c;
  }
  vtkNew<vtkImageDifference> d;
  d->SetInputData(figure.image);
  d->SetImageData(base);
  d->SetThreshold(static_cast<int>(kChannelThreshold));
  d->AllowShiftOff();
  d->AveragingOn();
  d->Update();
  c.error = d->GetThresholdedError();
  c.passed = c.error <= kMaxError;
  msg << name << ": thresholded error " << c.error << " (max " << kMaxError << "), raw error "
      << d->GetError();
  if (!c.passed) {
    write_png(figure.image, fresh);
    write_png(d->GetOutput(), diff);
    msg << "\n  baseline: " << baseline.string() << "\n  new:      " << fresh.string()
        << "\n  diff:     " << diff.string();
  } else {
    remove_failure_images();
  }
  c.message = msg.str();
  return c;
}

}  // namespace polygran::vis::test
