# polygran_vis: figures rendered off screen with VTK on an OSMesa context.
# See vis/offscreen_context.h for why the context is made the way it is, and
# docs/figures.md for the API.
# The top-level find_package(VTK) brings the rendering modules (optional
# components there, required here).
foreach(_module RenderingOpenGL2 RenderingFreeType ChartsCore ViewsContext2D
                RenderingContextOpenGL2 IOImage InteractionStyle)
  if(NOT TARGET VTK::${_module})
    message(FATAL_ERROR "polygran_vis needs VTK::${_module} (Debian: libvtk9-dev)")
  endif()
endforeach()
find_library(POLYGRAN_OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_path(POLYGRAN_OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)

add_library(polygran_vis STATIC
  offscreen_context.cpp
  palette.cpp
  frame.cpp
  figure_builder.cpp
  scenes.cpp
  plots.cpp
  animation.cpp
)
target_include_directories(polygran_vis PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(polygran_vis PRIVATE ${POLYGRAN_OSMESA_INCLUDE_DIR})
# libOSMesa comes first, so that GL entry points bind to it and not to libGL
# (glvnd), which VTK's libraries also bring in.
target_link_libraries(polygran_vis
  PUBLIC
    ${POLYGRAN_OSMESA_LIBRARY}
    polygran_sim
    VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
    VTK::IOXML VTK::IOXMLParser VTK::IOImage VTK::ImagingCore
    VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType
    VTK::RenderingAnnotation VTK::InteractionStyle
    VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContext2D VTK::RenderingContextOpenGL2
    VTK::FiltersCore VTK::FiltersGeneral
    ${CMAKE_DL_LIBS})
# Export the glX shims of offscreen_context.cpp from every executable that
# links us, so that GLEW's lookups bind to them (symbol interposition).
target_link_options(polygran_vis INTERFACE
  "LINKER:--export-dynamic-symbol=glXGetProcAddressARB"
  "LINKER:--export-dynamic-symbol=glXGetProcAddress"
  "LINKER:--export-dynamic-symbol=glXGetCurrentDisplay"
  "LINKER:--export-dynamic-symbol=glXQueryVersion"
  "LINKER:--export-dynamic-symbol=glXGetClientString")
target_compile_options(polygran_vis PRIVATE ${POLYGRAN_WARNINGS})
# Register VTK's object factories (OpenGL2 mappers, FreeType text, context
# 2D device) in our translation units.
vtk_module_autoinit(TARGETS polygran_vis MODULES
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle
  VTK::RenderingContextOpenGL2 VTK::RenderingContext2D VTK::ChartsCore VTK::ViewsContext2D)
