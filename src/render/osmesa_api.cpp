// Run-time loading of libOSMesa (see osmesa_api.h).
#include "osmesa_api.h"

#include <online_coverage/render/snapshot.h>

#include <dlfcn.h>

#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

namespace online_coverage
{
namespace render
{
namespace
{
/// Gallium drivers that work without a display; Mesa 22 segfaults in OSMesaCreateContextExt on others.
bool softwareDriver(const std::string& d) { return d == "llvmpipe" || d == "softpipe" || d == "swr" || d == "zink"; }

struct Loaded
{
  OsMesaApi api;
  std::string error;  //!< empty when api is complete
};

Loaded load()
{
  Loaded out;
  std::vector<std::string> names = { "libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so" };
  if (const char* env = std::getenv("ONLINE_COVERAGE_OSMESA"); env != nullptr && *env != '\0')
    names = { env };
  void* handle = nullptr;
  std::string tried;
  for (const std::string& n : names)
  {
    handle = ::dlopen(n.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle != nullptr)
      break;
    const char* why = ::dlerror();
    tried += (tried.empty() ? "" : "; ") + (why != nullptr ? std::string(why) : n);
  }
  if (handle == nullptr)
  {
    out.error = "OSMesa is not available at run time (Debian: apt-get install libosmesa6): " + tried;
    return out;
  }
  using GetProcAddress = OSMESAproc (*)(const char*);
  const auto get_proc = reinterpret_cast<GetProcAddress>(::dlsym(handle, "OSMesaGetProcAddress"));
  std::string missing;
  auto bind = [&](auto& f, const char* name) {
    void* p = ::dlsym(handle, name);
    if (p == nullptr && get_proc != nullptr)
      p = reinterpret_cast<void*>(get_proc(name));
    if (p == nullptr)
      missing += std::string(missing.empty() ? "" : ", ") + name;
    f = reinterpret_cast<std::remove_reference_t<decltype(f)>>(p);
  };
  OsMesaApi& a = out.api;
  bind(a.CreateContextExt, "OSMesaCreateContextExt");
  bind(a.MakeCurrent, "OSMesaMakeCurrent");
  bind(a.DestroyContext, "OSMesaDestroyContext");
  bind(a.BindTexture, "glBindTexture");
  bind(a.BlendFunc, "glBlendFunc");
  bind(a.Clear, "glClear");
  bind(a.ClearColor, "glClearColor");
  bind(a.ColorPointer, "glColorPointer");
  bind(a.DeleteTextures, "glDeleteTextures");
  bind(a.Disable, "glDisable");
  bind(a.DisableClientState, "glDisableClientState");
  bind(a.DrawArrays, "glDrawArrays");
  bind(a.Enable, "glEnable");
  bind(a.EnableClientState, "glEnableClientState");
  bind(a.Finish, "glFinish");
  bind(a.GenTextures, "glGenTextures");
  bind(a.GetError, "glGetError");
  bind(a.GetIntegerv, "glGetIntegerv");
  bind(a.LoadIdentity, "glLoadIdentity");
  bind(a.MatrixMode, "glMatrixMode");
  bind(a.Ortho, "glOrtho");
  bind(a.PixelStorei, "glPixelStorei");
  bind(a.TexCoordPointer, "glTexCoordPointer");
  bind(a.TexEnvi, "glTexEnvi");
  bind(a.TexImage2D, "glTexImage2D");
  bind(a.TexParameteri, "glTexParameteri");
  bind(a.VertexPointer, "glVertexPointer");
  bind(a.Viewport, "glViewport");
  if (!missing.empty())
    out.error = "OSMesa library lacks " + missing;
  return out;
}
}  // namespace

const OsMesaApi& osmesa()
{
  if (const char* d = std::getenv("GALLIUM_DRIVER"); d != nullptr && *d != '\0' && !softwareDriver(d))
    throw SnapshotError(std::string("OSMesa cannot render with GALLIUM_DRIVER=") + d +
                        " (use llvmpipe or softpipe, or unset it)");
  static const Loaded loaded = load();  // thread-safe initialisation
  if (!loaded.error.empty())
    throw SnapshotError(loaded.error);
  return loaded.api;
}

}  // namespace render
}  // namespace online_coverage
