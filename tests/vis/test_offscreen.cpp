// The off-screen context: OSMesa + vtkGenericOpenGLRenderWindow + GLEW's GLX
// look-ups answered by vis/offscreen_context.cpp, with DISPLAY unset.
#include <cstdlib>
#include <cstdio>

#include <gtest/gtest.h>

#include <vtkActor.h>
#include <vtkNew.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRegularPolygonSource.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include "vis/offscreen_context.h"

namespace polygran::vis {
namespace {

std::array<unsigned char, 3> at(vtkImageData* image, int i, int j) {
  auto* p = static_cast<unsigned char*>(image->GetScalarPointer(i, j, 0));
  return {p[0], p[1], p[2]};
}

// A renderer with a white background and a flat red square in the middle.
vtkSmartPointer<vtkRenderer> square_scene(int sides = 4, double angle = 45) {
  auto ren = vtkSmartPointer<vtkRenderer>::New();
  ren->SetBackground(1, 1, 1);
  vtkNew<vtkRegularPolygonSource> square;
  square->SetNumberOfSides(sides);
  square->SetRadius(0.5);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(square->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->SetOrientation(0, 0, angle);
  actor->GetProperty()->SetColor(1, 0, 0);
  actor->GetProperty()->LightingOff();
  ren->AddActor(actor);
  ren->ResetCamera();
  return ren;
}

TEST(Offscreen, RunsWithDisplayUnset) {
  EXPECT_EQ(std::getenv("DISPLAY"), nullptr) << "main() must unset DISPLAY";
  OffscreenCanvas canvas(32, 32, 0);
  vtkSmartPointer<vtkImageData> image = canvas.capture();
  ASSERT_NE(image, nullptr);
}

TEST(Offscreen, ProbeReportsCoreProfileOfAtLeast32) {
  const GlInfo info = probe_offscreen_gl();
  int major = 0, minor = 0;
  ASSERT_EQ(std::sscanf(info.version.c_str(), "%d.%d", &major, &minor), 2) << info.version;
  EXPECT_GE(major * 10 + minor, 32) << info.version;
  EXPECT_FALSE(info.renderer.empty());
  std::printf("off-screen GL: %s; %s; MSAA up to %d\n", info.version.c_str(), info.renderer.c_str(),
              info.max_samples);
}

TEST(Offscreen, CanvasDrawsAScene) {
  OffscreenCanvas canvas(80, 60, 0);
  vtkSmartPointer<vtkRenderer> ren = square_scene();
  canvas.window()->AddRenderer(ren);
  vtkSmartPointer<vtkImageData> image = canvas.capture();
  const int* dims = image->GetDimensions();
  EXPECT_EQ(dims[0], 80);
  EXPECT_EQ(dims[1], 60);
  EXPECT_EQ(image->GetNumberOfScalarComponents(), 3);
  EXPECT_EQ(at(image, 40, 30), (std::array<unsigned char, 3>{255, 0, 0}));  // the square
  EXPECT_EQ(at(image, 1, 1), (std::array<unsigned char, 3>{255, 255, 255}));  // background
}

TEST(Offscreen, FreeTypeTextRenders) {
  OffscreenCanvas canvas(120, 40, 0);
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(1, 1, 1);
  vtkNew<vtkTextActor> text;
  text->SetInput("k_coh");
  text->GetTextProperty()->SetFontSize(24);
  text->GetTextProperty()->SetColor(0, 0, 0);
  text->SetPosition(4, 8);
  ren->AddActor2D(text);
  canvas.window()->AddRenderer(ren);
  vtkSmartPointer<vtkImageData> image = canvas.capture();
  int dark = 0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 120; ++i)
      if (at(image, i, j)[0] < 100) ++dark;
  EXPECT_GT(dark, 60) << "no glyphs drawn";
}

TEST(Offscreen, MultisamplingBlendsEdges) {
  auto intermediate = [](int samples) {
    OffscreenCanvas canvas(64, 64, samples);
    canvas.window()->AddRenderer(square_scene(4, 30));
    vtkSmartPointer<vtkImageData> image = canvas.capture();
    int mixed = 0;
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        const auto p = at(image, i, j);
        if (p[1] > 20 && p[1] < 235) ++mixed;  // neither red nor white
      }
    return mixed;
  };
  EXPECT_EQ(intermediate(0), 0);
  EXPECT_GT(intermediate(4), 20);
}

TEST(Offscreen, CanvasesMadeOneAfterAnotherEachDrawAtTheirOwnSize) {
  for (int k = 0; k < 5; ++k) {
    OffscreenCanvas canvas(40 + k, 30, 4);
    canvas.window()->AddRenderer(square_scene());
    vtkSmartPointer<vtkImageData> image = canvas.capture();
    EXPECT_EQ(image->GetDimensions()[0], 40 + k);
    EXPECT_EQ(at(image, (40 + k) / 2, 15)[1], 0);
  }
}

TEST(Offscreen, RejectsBadSizes) {
  EXPECT_THROW(OffscreenCanvas(0, 10), OffscreenError);
  EXPECT_THROW(OffscreenCanvas(10, -1), OffscreenError);
}

}  // namespace
}  // namespace polygran::vis
