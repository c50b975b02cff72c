# viewer/: the 3-D scene and the plots shared by the live viewer and the
# headless renderer (`granmix render`, `figures`, `export`), built on VTK 9.1.
# Its targets include viewer/ and the engine's public headers and nothing of
# src/: files are the programs' (src/viewer_io), so `#include "io/..."` here
# does not compile. The programs and the tests are in src/ and tests/.
#
#   granmix_viewer      scene, charts, plots: no window, no context (a new
#                       file is one line in target_sources below). The live
#                       viewer's window parts build on it (granmix_live below).
#   granmix_offscreen   the headless context (OSMesa) and render window, for
#                       programs that never open a window (granmix, tests).
#                       Kept apart on purpose: it links libOSMesa first and
#                       exports GLX stand-ins (osmesa_context.cpp), which would
#                       break a GLFW/GLX program linked with it.

# C is enabled in the top-level project() because VTK's MPI dependency needs it.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel
  FiltersSources
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
  RenderingContext2D RenderingContextOpenGL2 ChartsCore
  IOImage IOXML IOXMLParser
  InteractionStyle  # the live viewer's mouse: trackball camera
  RenderingGL2PSOpenGL2 IOExportGL2PS)

add_library(granmix_viewer STATIC)
target_sources(granmix_viewer PRIVATE
  style.cpp
  rich_text.cpp
  scene.cpp
  sphere_mapper.cpp
  plot.cpp
  plot_layout.cpp
  glyph_outlines.cpp
  charts.cpp
  series.cpp
  image.cpp
)
find_package(PNG REQUIRED)  # image.cpp writes PNGs with libpng (Debian's libpng-dev)
# GL2PS (Debian's libgl2ps-dev, which VTK's exporter uses too): glyph_outlines.cpp
# and gl2ps_page.cpp write vector pages through it.
find_path(GL2PS_INCLUDE_DIR gl2ps.h REQUIRED)
find_library(GL2PS_LIBRARY NAMES gl2ps REQUIRED)
target_include_directories(granmix_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${GL2PS_INCLUDE_DIR})
target_link_libraries(granmix_viewer
  PUBLIC granmix_engine ${VTK_LIBRARIES}
  PRIVATE PNG::PNG ${GL2PS_LIBRARY} granmix_warnings)
# VTK's object factories (OpenGL2 classes, FreeType text, GL2PS) register
# themselves in whatever links this library.
vtk_module_autoinit(TARGETS granmix_viewer MODULES ${VTK_LIBRARIES})

# OSMesa: Debian's libosmesa6-dev.
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_library(OSMESA_LIBRARY NAMES OSMesa OSMesa16 OSMesa32 REQUIRED)

add_library(granmix_offscreen STATIC)
target_sources(granmix_offscreen PRIVATE
  osmesa_context.cpp
  offscreen_window.cpp
  pdf_compress.cpp
  gl2ps_page.cpp
)
target_include_directories(granmix_offscreen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${OSMESA_INCLUDE_DIR} ${GL2PS_INCLUDE_DIR})
# libOSMesa first: VTK's direct OpenGL 1.1 calls must reach it, not glvnd's libGL.
find_package(qpdf REQUIRED)  # pdf_compress.cpp: Debian's libqpdf-dev
target_compile_definitions(granmix_offscreen PRIVATE POINTERHOLDER_TRANSITION=4)  # qpdf without its old PointerHolder
target_link_libraries(granmix_offscreen
  PUBLIC ${OSMESA_LIBRARY} granmix_viewer ${CMAKE_DL_LIBS}
  PRIVATE qpdf::libqpdf ${GL2PS_LIBRARY} granmix_warnings)
vtk_module_autoinit(TARGETS granmix_offscreen MODULES ${VTK_LIBRARIES})  # GL2PS exporter, PNG
# The GLX stand-ins must be visible to libGLEW: export them from every
# executable that links this (see osmesa_context.cpp).
target_link_options(granmix_offscreen INTERFACE
  "LINKER:--export-dynamic-symbol=glXGetProcAddressARB"
  "LINKER:--export-dynamic-symbol=glXGetProcAddress"
  "LINKER:--export-dynamic-symbol=glXGetCurrentDisplay"
  "LINKER:--export-dynamic-symbol=glXQueryVersion"
  "LINKER:--export-dynamic-symbol=glXGetClientString"
  "LINKER:--export-dynamic-symbol=glXQueryExtensionsString")

# ---- The live viewer ------------------------------------------------------------
#   granmix_worker      the engine in a worker thread (worker.cpp) and the
#                       triple buffer: no VTK, no window (the TSan test uses it).
#   granmix_live        the GLFW window, ImGui panels and VTK-in-ImGui views,
#                       on top of granmix_viewer. Kept out of granmix_viewer so
#                       that the headless programs need neither GLFW nor ImGui.
# The program (src/viewer_main.cpp) hands both what they read and write
# (live_files.hpp, done by src/viewer_io).
add_library(granmix_worker STATIC worker.cpp)
target_include_directories(granmix_worker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granmix_worker PUBLIC granmix_engine Threads::Threads PRIVATE granmix_warnings)

find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # Debian's libimgui-dev 1.86 (GLFW + OpenGL3 backends inside)
find_package(OpenGL REQUIRED)  # OpenGL 1.1 entry points (glReadPixels, ...) come from libGL itself
if(NOT TARGET GLEW::GLEW)
  find_package(GLEW REQUIRED)  # the GL loader VTK uses; window_context.cpp calls a few GL functions through it
endif()

add_library(granmix_live STATIC window_context.cpp ui.cpp ui_panels.cpp)
target_include_directories(granmix_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granmix_live
  PUBLIC granmix_worker granmix_viewer
  PRIVATE glfw PkgConfig::IMGUI GLEW::GLEW OpenGL::GL granmix_warnings)
