#include "raster.h"

#include <array>
#include <string>

namespace online_coverage
{
namespace render
{
namespace
{
/// RAII for the OSMesa context and its colour buffer.
class OffscreenContext
{
public:
  OffscreenContext(const OsMesaApi& gl, int width, int height)
    : gl_(gl), buffer_(static_cast<std::size_t>(width) * height * 4)
  {
    context_ = gl_.CreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (context_ == nullptr)
      throw SnapshotError("OSMesa: cannot create an offscreen OpenGL context");
    if (!gl_.MakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height))
    {
      gl_.DestroyContext(context_);
      throw SnapshotError("OSMesa: cannot make a " + std::to_string(width) + "x" + std::to_string(height) +
                          " px offscreen context current");
    }
  }
  ~OffscreenContext()
  {
    gl_.MakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    gl_.DestroyContext(context_);
  }
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  /// RGBA, rows bottom-up (GL's order).
  const std::vector<std::uint8_t>& buffer() const { return buffer_; }

private:
  const OsMesaApi& gl_;
  std::vector<std::uint8_t> buffer_;
  OSMesaContext context_ = nullptr;
};

void draw(const OsMesaApi& gl, const Mesh& mesh)
{
  if (mesh.empty())
    return;
  gl.VertexPointer(2, GL_FLOAT, 0, mesh.xy.data());
  gl.ColorPointer(4, GL_UNSIGNED_BYTE, 0, mesh.colour.data());
  gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(mesh.xy.size() / 2));
}

/// The tiles: one texel per tile on one quad over map_box.
void drawTiles(const OsMesaApi& gl, int cols, int rows, const std::vector<std::uint8_t>& texels, const Box& map_box)
{
  GLuint texture = 0;
  gl.GenTextures(1, &texture);
  gl.BindTexture(GL_TEXTURE_2D, texture);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, cols, rows, 0, GL_RGB, GL_UNSIGNED_BYTE, texels.data());
  gl.Enable(GL_TEXTURE_2D);
  gl.TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
  const std::array<float, 8> quad = { float(map_box.x0), float(map_box.y1), float(map_box.x1), float(map_box.y1),
                                      float(map_box.x1), float(map_box.y0), float(map_box.x0), float(map_box.y0) };
  const std::array<float, 8> uv = { 0.f, 0.f, 1.f, 0.f, 1.f, 1.f, 0.f, 1.f };
  gl.EnableClientState(GL_VERTEX_ARRAY);
  gl.EnableClientState(GL_TEXTURE_COORD_ARRAY);
  gl.VertexPointer(2, GL_FLOAT, 0, quad.data());
  gl.TexCoordPointer(2, GL_FLOAT, 0, uv.data());
  gl.DrawArrays(GL_TRIANGLE_FAN, 0, 4);
  gl.DisableClientState(GL_TEXTURE_COORD_ARRAY);
  gl.Disable(GL_TEXTURE_2D);
  gl.DeleteTextures(1, &texture);
}

/// Box-filters ss x ss pixels of an RGBA framebuffer (rows bottom-up, GL's order) into an RGB image of
/// width x height (rows top-down).
Image downsample(const std::vector<std::uint8_t>& buf, int width, int height, int ss)
{
  const int W = width * ss, H = height * ss;
  Image image;
  image.width = width;
  image.height = height;
  image.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  const unsigned n = static_cast<unsigned>(ss * ss);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
    {
      unsigned sum[3] = { 0, 0, 0 };
      for (int dy = 0; dy < ss; ++dy)
      {
        const std::size_t gl_row = static_cast<std::size_t>(H - 1 - (y * ss + dy));
        const std::uint8_t* p = &buf[(gl_row * W + static_cast<std::size_t>(x) * ss) * 4];
        for (int dx = 0; dx < ss; ++dx, p += 4)
        {
          sum[0] += p[0];
          sum[1] += p[1];
          sum[2] += p[2];
        }
      }
      std::uint8_t* o = &image.rgb[3 * (static_cast<std::size_t>(y) * width + x)];
      for (int c = 0; c < 3; ++c)
        o[c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
    }
  return image;
}

}  // namespace

Image rasterise(const OsMesaApi& gl, const SnapshotLayout& layout, int ss, int cols, int rows,
                const std::vector<std::uint8_t>& texels, const Box& map_box, const std::vector<const Mesh*>& layers)
{
  const int W = layout.width * ss, H = layout.height * ss;
  OffscreenContext context(gl, W, H);
  GLint max_texture = 0;
  gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
  if (cols > max_texture || rows > max_texture)
    throw SnapshotError("the map's " + std::to_string(cols) + "x" + std::to_string(rows) +
                        " tiles exceed the GL texture limit of " + std::to_string(max_texture));
  gl.Viewport(0, 0, W, H);
  gl.MatrixMode(GL_PROJECTION);
  gl.LoadIdentity();
  gl.Ortho(0, layout.width, layout.height, 0, -1, 1);  // image pixels, y down
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadIdentity();
  gl.Disable(GL_DEPTH_TEST);
  gl.ClearColor(kBackgroundColour.r / 255.f, kBackgroundColour.g / 255.f, kBackgroundColour.b / 255.f, 1.f);
  gl.Clear(GL_COLOR_BUFFER_BIT);

  drawTiles(gl, cols, rows, texels, map_box);

  gl.Enable(GL_BLEND);
  gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl.EnableClientState(GL_COLOR_ARRAY);
  for (const Mesh* m : layers)
    draw(gl, *m);
  gl.DisableClientState(GL_COLOR_ARRAY);
  gl.DisableClientState(GL_VERTEX_ARRAY);
  gl.Finish();
  if (const GLenum err = gl.GetError(); err != GL_NO_ERROR)
    throw SnapshotError("OpenGL error " + std::to_string(err) + " while drawing the snapshot");
  return downsample(context.buffer(), layout.width, layout.height, ss);
}

}  // namespace render
}  // namespace online_coverage
