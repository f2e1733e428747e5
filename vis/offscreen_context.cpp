// See offscreen_context.h for why this is done this way.
#include "vis/offscreen_context.h"

#include <dlfcn.h>

#include <GL/osmesa.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkWindowToImageFilter.h>

#ifndef GL_MAX_SAMPLES
#define GL_MAX_SAMPLES 0x8D57
#endif

// ---------------------------------------------------------------------------
// The GLX functions that Debian's GLEW (GLX build) calls during glewInit.
// They are defined here, with C linkage and default visibility, and exported
// from every executable that links polygran_vis (see vis/CMakeLists.txt), so
// that the dynamic linker binds GLEW's references to them instead of libGL's.
// GL/glx.h is deliberately not included: Display* is passed as void*, which
// has the same ABI.
//   glXGetProcAddressARB  GLEW's glewGetProcAddress: GL names are answered by
//                         OSMesaGetProcAddress, the three glX names below by
//                         these functions, other glX names with null (GLEW
//                         then marks those GLX extensions as absent).
//   glXGetCurrentDisplay  must be non-null, or glewInit reports "no GLX
//                         display": a dummy address that nobody dereferences.
//   glXQueryVersion       GLX 1.4, without asking any X server.
//   glXGetClientString    no GLX extensions.
// ---------------------------------------------------------------------------
extern "C" {
using PolygranGlxProc = void (*)();

__attribute__((visibility("default"))) void* glXGetCurrentDisplay(void) {
  static char dummy_display;
  return &dummy_display;
}

__attribute__((visibility("default"))) int glXQueryVersion(void* /*display*/, int* major,
                                                           int* minor) {
  if (major) *major = 1;
  if (minor) *minor = 4;
  return 1;
}

__attribute__((visibility("default"))) const char* glXGetClientString(void* /*display*/,
                                                                      int /*name*/) {
  return "";
}

__attribute__((visibility("default"))) PolygranGlxProc glXGetProcAddressARB(
    const unsigned char* proc_name) {
  const char* name = reinterpret_cast<const char*>(proc_name);
  if (name == nullptr) return nullptr;
  if (std::strcmp(name, "glXGetCurrentDisplay") == 0)
    return reinterpret_cast<PolygranGlxProc>(&glXGetCurrentDisplay);
  if (std::strcmp(name, "glXQueryVersion") == 0)
    return reinterpret_cast<PolygranGlxProc>(&glXQueryVersion);
  if (std::strcmp(name, "glXGetClientString") == 0)
    return reinterpret_cast<PolygranGlxProc>(&glXGetClientString);
  if (std::strncmp(name, "glX", 3) == 0) return nullptr;
  return reinterpret_cast<PolygranGlxProc>(OSMesaGetProcAddress(name));
}

__attribute__((visibility("default"))) PolygranGlxProc glXGetProcAddress(
    const unsigned char* proc_name) {
  return glXGetProcAddressARB(proc_name);
}
}  // extern "C"

namespace polygran::vis {
namespace {

// Which shared object the process-wide lookup of `symbol` lands in.
std::string provider_of(const char* symbol) {
  void* address = dlsym(RTLD_DEFAULT, symbol);
  Dl_info info{};
  if (address == nullptr || dladdr(address, &info) == 0 || info.dli_fname == nullptr) return {};
  return info.dli_fname;
}

// The checks that catch a wrongly linked program before VTK renders blank.
void check_bindings() {
  const std::string gl = provider_of("glGetString");
  if (gl.find("OSMesa") == std::string::npos) {
    throw OffscreenError(
        "off-screen rendering: glGetString is bound to '" + gl +
        "', not to libOSMesa: link libOSMesa before libGL/libOpenGL (link polygran_vis, "
        "which does so)");
  }
  const std::string glx = provider_of("glXGetProcAddressARB");
  if (!glx.empty() && glx.find("libGL") != std::string::npos) {
    throw OffscreenError(
        "off-screen rendering: glXGetProcAddressARB resolves to '" + glx +
        "'; the executable must export polygran_vis's glX shims (use the link options of "
        "polygran_vis)");
  }
}

OSMesaContext create_context() {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            8,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            2,
                            0};
  OSMesaContext context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context == nullptr)
    throw OffscreenError("off-screen rendering: OSMesaCreateContextAttribs failed (GL 3.2 core)");
  return context;
}

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : std::string();
}

}  // namespace

struct OffscreenCanvas::Impl {
  int width = 0;
  int height = 0;
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // OSMesa's colour buffer (RGBA)
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkCallbackCommand> on_make_current;
  vtkNew<vtkCallbackCommand> on_is_current;
  vtkNew<vtkCallbackCommand> on_supports_gl;
  vtkNew<vtkCallbackCommand> on_is_direct;

  void make_current() {
    if (OSMesaGetCurrentContext() == context) return;
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height))
      throw OffscreenError("off-screen rendering: OSMesaMakeCurrent failed");
  }
};

GlInfo probe_offscreen_gl() {
  OffscreenCanvas canvas(8, 8, 0);  // makes and checks the context
  GlInfo info;
  info.version = gl_string(GL_VERSION);
  info.renderer = gl_string(GL_RENDERER);
  GLint samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &samples);
  info.max_samples = samples;
  return info;
}

OffscreenCanvas::OffscreenCanvas(int width, int height, int multisamples)
    : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw OffscreenError("off-screen rendering: bad canvas size " + std::to_string(width) + "x" +
                         std::to_string(height));
  Impl& d = *impl_;
  d.width = width;
  d.height = height;
  d.buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
  d.context = create_context();
  try {
    d.make_current();
    check_bindings();
    if (gl_string(GL_VERSION).empty())
      throw OffscreenError("off-screen rendering: glGetString(GL_VERSION) is empty");
  } catch (...) {
    OSMesaDestroyContext(d.context);
    throw;
  }
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);

  d.on_make_current->SetClientData(&d);
  d.on_make_current->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<Impl*>(self)->make_current();
  });
  d.on_is_current->SetClientData(&d);
  d.on_is_current->SetCallback([](vtkObject*, unsigned long, void* self, void* call_data) {
    *static_cast<bool*>(call_data) = OSMesaGetCurrentContext() == static_cast<Impl*>(self)->context;
  });
  d.on_supports_gl->SetCallback(
      [](vtkObject*, unsigned long, void*, void* call_data) { *static_cast<int*>(call_data) = 1; });
  d.on_is_direct->SetCallback(
      [](vtkObject*, unsigned long, void*, void* call_data) { *static_cast<int*>(call_data) = 1; });

  d.window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  d.window->AddObserver(vtkCommand::WindowMakeCurrentEvent, d.on_make_current);
  d.window->AddObserver(vtkCommand::WindowIsCurrentEvent, d.on_is_current);
  d.window->AddObserver(vtkCommand::WindowSupportsOpenGLEvent, d.on_supports_gl);
  d.window->AddObserver(vtkCommand::WindowIsDirectEvent, d.on_is_direct);
  d.window->SetSize(width, height);
  d.window->SetScreenSize(width, height);
  d.window->SetOffScreenRendering(1);
  d.window->SetMultiSamples(std::clamp(multisamples, 0, static_cast<int>(max_samples)));
  d.window->SetDPI(72);  // font sizes given in points are then pixels
  d.window->SetMapped(1);
  d.window->SetIsDirect(1);
  d.window->SetSupportsOpenGL(1);
  d.window->SetIsCurrent(true);
}

OffscreenCanvas::~OffscreenCanvas() {
  Impl& d = *impl_;
  try {
    d.make_current();
    d.window->Finalize();  // releases VTK's GL resources while the context lives
  } catch (...) {
    // A destructor must not throw; the context is released below either way.
  }
  d.window->RemoveAllObservers();
  d.window = nullptr;
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(d.context);
}

vtkRenderWindow* OffscreenCanvas::window() const { return impl_->window; }
int OffscreenCanvas::width() const { return impl_->width; }
int OffscreenCanvas::height() const { return impl_->height; }

vtkSmartPointer<vtkImageData> OffscreenCanvas::capture() {
  impl_->make_current();
  impl_->window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(impl_->window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  return image;
}

}  // namespace polygran::vis
