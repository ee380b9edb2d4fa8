// OSMesa and the OpenGL 1.x entry points the snapshots use, loaded at run time (private to the render library).
//
// libOSMesa is opened with dlopen rather than linked, so that a machine without it still runs every tool
// (coverage_bench without --snapshots) and a snapshot fails with a SnapshotError saying what is missing,
// instead of the dynamic linker refusing to start the program.
#pragma once

#include <GL/osmesa.h>

namespace online_coverage
{
namespace render
{
/// The entry points, named as in GL without the gl/OSMesa prefix.
struct OsMesaApi
{
  decltype(&::OSMesaCreateContextExt) CreateContextExt = nullptr;
  decltype(&::OSMesaMakeCurrent) MakeCurrent = nullptr;
  decltype(&::OSMesaDestroyContext) DestroyContext = nullptr;

  decltype(&::glBindTexture) BindTexture = nullptr;
  decltype(&::glBlendFunc) BlendFunc = nullptr;
  decltype(&::glClear) Clear = nullptr;
  decltype(&::glClearColor) ClearColor = nullptr;
  decltype(&::glColorPointer) ColorPointer = nullptr;
  decltype(&::glDeleteTextures) DeleteTextures = nullptr;
  decltype(&::glDisable) Disable = nullptr;
  decltype(&::glDisableClientState) DisableClientState = nullptr;
  decltype(&::glDrawArrays) DrawArrays = nullptr;
  decltype(&::glEnable) Enable = nullptr;
  decltype(&::glEnableClientState) EnableClientState = nullptr;
  decltype(&::glFinish) Finish = nullptr;
  decltype(&::glGenTextures) GenTextures = nullptr;
  decltype(&::glGetError) GetError = nullptr;
  decltype(&::glGetIntegerv) GetIntegerv = nullptr;
  decltype(&::glLoadIdentity) LoadIdentity = nullptr;
  decltype(&::glMatrixMode) MatrixMode = nullptr;
  decltype(&::glOrtho) Ortho = nullptr;
  decltype(&::glPixelStorei) PixelStorei = nullptr;
  decltype(&::glTexCoordPointer) TexCoordPointer = nullptr;
  decltype(&::glTexEnvi) TexEnvi = nullptr;
  decltype(&::glTexImage2D) TexImage2D = nullptr;
  decltype(&::glTexParameteri) TexParameteri = nullptr;
  decltype(&::glVertexPointer) VertexPointer = nullptr;
  decltype(&::glViewport) Viewport = nullptr;
};

/**
 * The OSMesa library, opened on first use: $ONLINE_COVERAGE_OSMESA if set (only that), else libOSMesa.so.8,
 * libOSMesa.so.6, libOSMesa.so. Thread-safe; the library stays loaded.
 * @throws SnapshotError when no library opens or an entry point is missing, or GALLIUM_DRIVER names a driver
 *         OSMesa cannot use (Mesa crashes on those instead of failing)
 */
const OsMesaApi& osmesa();

}  // namespace render
}  // namespace online_coverage
