// Off-screen OpenGL for VTK without a display: one OSMesa context per canvas.
//
// Why this file exists (Debian 12, VTK 9.1):
//  * Debian's VTK is built for X only: there is no vtkOSOpenGLRenderWindow and
//    no EGL window, so VTK cannot make an off-screen context by itself.
//  * We therefore make the context ourselves with OSMesa (Mesa's software
//    renderer, llvmpipe) and let VTK draw on it through
//    vtkGenericOpenGLRenderWindow, which uses whatever context is current.
//  * VTK initialises GL through GLEW, and Debian's GLEW is the GLX build: it
//    looks every GL function up with glXGetProcAddressARB (libGL's dispatch,
//    which knows nothing of OSMesa: glewInit fails with "Missing GL version"),
//    and then asks GLX for a display and its version. offscreen_context.cpp
//    defines those few glX* functions itself; the link options of
//    polygran_vis export them from the executable, so that they take
//    precedence over libGL's (symbol interposition) and answer from
//    OSMesaGetProcAddress.
//  * GL 1.x entry points that VTK calls directly (glClear, glGetString, ...)
//    are bound by the dynamic linker to the first library that defines them:
//    libOSMesa must be loaded before libGL/libOpenGL. polygran_vis links
//    OSMesa first; OffscreenCanvas checks this at run time and throws with an
//    explanation if it is not so.
// Consequence: a program that links polygran_vis cannot also open GLX windows.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include <vtkSmartPointer.h>

#include <vtkImageData.h>
class vtkRenderWindow;

namespace polygran::vis {

// Thrown when no off-screen OpenGL context can be made or used.
class OffscreenError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// What the off-screen GL implementation reports (for logs and tests).
struct GlInfo {
  std::string version;   // GL_VERSION, e.g. "4.5 (Core Profile) Mesa 22.3.6"
  std::string renderer;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  int max_samples = 0;   // GL_MAX_SAMPLES: the most multisampling available
};

// Opens a throw-away context and reports on it. Throws OffscreenError.
GlInfo probe_offscreen_gl();

// A window of width x height pixels that VTK renders into, off screen.
// Owns one OSMesa context (GL 3.2+ core profile) and its colour buffer, and a
// vtkGenericOpenGLRenderWindow drawing on it. Add renderers to window(), then
// capture(). Anything else that holds the window (a vtkContextView, say) must
// be destroyed before the canvas. Not copyable; one thread at a time.
class OffscreenCanvas {
public:
  // multisamples: MSAA samples of VTK's render framebuffer (0 = none);
  // clamped to what the implementation offers.
  OffscreenCanvas(int width, int height, int multisamples = 8);
  ~OffscreenCanvas();
  OffscreenCanvas(const OffscreenCanvas&) = delete;
  OffscreenCanvas& operator=(const OffscreenCanvas&) = delete;

  vtkRenderWindow* window() const;
  int width() const;
  int height() const;

  // Renders the window and returns its pixels as RGB unsigned char,
  // width x height, row 0 at the bottom (VTK's image convention).
  vtkSmartPointer<vtkImageData> capture();

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace polygran::vis
