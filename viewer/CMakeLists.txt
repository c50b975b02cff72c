# viewer/: the 3-D scene and the plots shared by the live viewer and the
# headless renderer (`granmix render`, `figures`, `export`), built on VTK 9.1.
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
  PRIVATE granmix_io PNG::PNG ${GL2PS_LIBRARY} granmix_warnings)  # granmix_io: PNGs are written atomically (io/atomic_file.hpp)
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
#   granmix-viewer      the program (src/viewer_main.cpp).
add_library(granmix_worker STATIC worker.cpp)
target_include_directories(granmix_worker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granmix_worker PUBLIC granmix_engine granmix_io Threads::Threads PRIVATE granmix_warnings)

find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # Debian's libimgui-dev 1.86 (GLFW + OpenGL3 backends inside)
find_package(OpenGL REQUIRED)  # OpenGL 1.1 entry points (glReadPixels, ...) come from libGL itself
if(NOT TARGET GLEW::GLEW)
  find_package(GLEW REQUIRED)  # the GL loader VTK uses; window_context.cpp calls a few GL functions through it
endif()

add_library(granmix_live STATIC window_context.cpp ui.cpp)
target_include_directories(granmix_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granmix_live
  PUBLIC granmix_worker granmix_viewer granmix_io
  PRIVATE glfw PkgConfig::IMGUI GLEW::GLEW OpenGL::GL granmix_warnings)

find_package(CLI11 REQUIRED)
add_executable(granmix-viewer ${PROJECT_SOURCE_DIR}/src/viewer_main.cpp)
target_link_libraries(granmix-viewer PRIVATE granmix_live granmix_cli CLI11::CLI11 granmix_warnings)
vtk_module_autoinit(TARGETS granmix-viewer MODULES ${VTK_LIBRARIES})

if(GRANMIX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  include(${PROJECT_SOURCE_DIR}/tests/labels.cmake)
  set(_worker_test ${PROJECT_SOURCE_DIR}/tests/worker_test.cpp)

  # The engine/UI hand-off (Worker, TripleBuffer), plain.
  add_executable(worker_tests ${_worker_test})
  target_include_directories(worker_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(worker_tests PRIVATE granmix_worker GTest::gtest GTest::gtest_main granmix_warnings)
  granmix_discover_tests(worker_tests PROPERTIES TIMEOUT 300 SLOW Worker.TheReaderNeverWaitsForALongBatch)

  # The same under ThreadSanitizer: the worker, the test and a copy of the
  # engine are instrumented (granmix_io is not: it runs on the worker thread
  # only). Any report fails the test (halt_on_error).
  if(NOT GRANMIX_SANITIZE)
    get_target_property(_engine_sources granmix_engine SOURCES)
    get_target_property(_engine_dir granmix_engine SOURCE_DIR)
    list(TRANSFORM _engine_sources PREPEND ${_engine_dir}/ REGEX "^[^/]")
    add_executable(worker_tsan_tests ${_worker_test} worker.cpp ${_engine_sources})
    target_include_directories(worker_tsan_tests PRIVATE
      ${PROJECT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR} ${_engine_dir}/include ${_engine_dir}/src)
    target_compile_options(worker_tsan_tests PRIVATE -fsanitize=thread -fno-omit-frame-pointer -g -O1)
    target_link_options(worker_tsan_tests PRIVATE -fsanitize=thread)
    target_link_libraries(worker_tsan_tests PRIVATE granmix_io Eigen3::Eigen Threads::Threads GTest::gtest GTest::gtest_main)
    granmix_discover_tests(worker_tsan_tests PREFIX tsan. LABEL slow
      PROPERTIES TIMEOUT 600 ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1")
  endif()

  # Bad options and configs are refused before a window opens: no X server.
  add_test(NAME viewer_bad_input COMMAND ${CMAKE_COMMAND}
    -DVIEWER=$<TARGET_FILE:granmix-viewer> -DCONFIG=${PROJECT_SOURCE_DIR}/assets/viewer_small.toml
    -P ${PROJECT_SOURCE_DIR}/tests/viewer_bad_input.cmake)
  set_tests_properties(viewer_bad_input PROPERTIES LABELS gui TIMEOUT 120)

  # The program under Xvfb (Mesa software GL): scripted mode, then a check of
  # its screenshot.
  add_executable(viewer_screenshot_check ${PROJECT_SOURCE_DIR}/tests/viewer_screenshot_check.cpp)
  target_link_libraries(viewer_screenshot_check PRIVATE granmix_viewer granmix_warnings)
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    add_test(NAME viewer_xvfb_screenshot COMMAND ${CMAKE_COMMAND}
      -DVIEWER=$<TARGET_FILE:granmix-viewer> -DCHECKER=$<TARGET_FILE:viewer_screenshot_check>
      -DXVFB_RUN=${XVFB_RUN} -DCONFIG=${PROJECT_SOURCE_DIR}/assets/viewer_small.toml
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/viewer_xvfb
      -P ${PROJECT_SOURCE_DIR}/tests/viewer_xvfb.cmake)
    set_tests_properties(viewer_xvfb_screenshot PROPERTIES LABELS gui TIMEOUT 400)
    add_test(NAME viewer_three_species COMMAND ${CMAKE_COMMAND}
      -DVIEWER=$<TARGET_FILE:granmix-viewer> -DXVFB_RUN=${XVFB_RUN}
      -DCONFIG=${PROJECT_SOURCE_DIR}/assets/viewer_small.toml -DWORK=${CMAKE_CURRENT_BINARY_DIR}/viewer_species
      -P ${PROJECT_SOURCE_DIR}/tests/viewer_species.cmake)
    set_tests_properties(viewer_three_species PROPERTIES LABELS gui TIMEOUT 300)
    # mouse orbit and zoom, driven by xdotool
    find_program(XDOTOOL xdotool)
    if(XDOTOOL)
      add_executable(viewer_scene_diff ${PROJECT_SOURCE_DIR}/tests/viewer_scene_diff.cpp)
      target_link_libraries(viewer_scene_diff PRIVATE granmix_viewer granmix_warnings)
      add_test(NAME viewer_mouse_orbit_and_zoom
        COMMAND ${XVFB_RUN} -a -s "-screen 0 1200x800x24" ${PROJECT_SOURCE_DIR}/tests/viewer_mouse.sh
          $<TARGET_FILE:granmix-viewer> $<TARGET_FILE:viewer_scene_diff>
          ${PROJECT_SOURCE_DIR}/assets/viewer_small.toml ${CMAKE_CURRENT_BINARY_DIR}/viewer_mouse)
      set_tests_properties(viewer_mouse_orbit_and_zoom PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
      # middle-button pan and the keyboard shortcuts (3: top view, .: step)
      add_test(NAME viewer_pan_and_keys
        COMMAND ${XVFB_RUN} -a -s "-screen 0 1200x800x24" ${PROJECT_SOURCE_DIR}/tests/viewer_keys.sh
          $<TARGET_FILE:granmix-viewer> $<TARGET_FILE:viewer_scene_diff>
          ${PROJECT_SOURCE_DIR}/assets/viewer_small.toml ${CMAKE_CURRENT_BINARY_DIR}/viewer_keys)
      set_tests_properties(viewer_pan_and_keys PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
      # short taps and clicks at two frames a second: none lost, none merged
      add_test(NAME viewer_taps_at_a_low_frame_rate
        COMMAND ${XVFB_RUN} -a -s "-screen 0 1200x800x24" ${PROJECT_SOURCE_DIR}/tests/viewer_taps.sh
          $<TARGET_FILE:granmix-viewer> ${PROJECT_SOURCE_DIR}/assets/viewer_small.toml ${CMAKE_CURRENT_BINARY_DIR}/viewer_taps)
      set_tests_properties(viewer_taps_at_a_low_frame_rate PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
    endif()
  else()
    message(STATUS "xvfb-run not found: the live viewer's screenshot test is not built (apt-get install xvfb xauth)")
  endif()
endif()
