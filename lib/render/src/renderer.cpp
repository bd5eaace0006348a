// OSMesa GL 4.5 core renderer. The only file that includes GL headers.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
// osmesa.h pulls in GL/gl.h, which includes GL/glext.h with the 4.5 prototypes.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

#include "rmpbench/core/error.h"
#include "rmpbench/render/renderer.h"

namespace rmpbench {

namespace {

/// A GL object name created by Gen and deleted by Del (buffers, vertex arrays, framebuffers,
/// renderbuffers). The owning context must be current at construction and destruction.
template <void (*Gen)(GLsizei, GLuint*), void (*Del)(GLsizei, const GLuint*)>
class GlObject {
 public:
  GlObject() { Gen(1, &id_); }
  ~GlObject() {
    if (id_) Del(1, &id_);
  }
  GlObject(const GlObject&) = delete;  // NOTE: a GL name has exactly one owner.
  GlObject& operator=(const GlObject&) = delete;
  GLuint id() const { return id_; }

 private:
  GLuint id_ = 0;
};
using GlBuffer = GlObject<glGenBuffers, glDeleteBuffers>;
using GlVertexArray = GlObject<glGenVertexArrays, glDeleteVertexArrays>;
using GlFramebuffer = GlObject<glGenFramebuffers, glDeleteFramebuffers>;
using GlRenderbuffer = GlObject<glGenRenderbuffers, glDeleteRenderbuffers>;

/// A linked shader program.
class GlProgram {
 public:
  GlProgram(const char* vertex_src, const char* fragment_src) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex_src);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment_src);
    id_ = glCreateProgram();
    glAttachShader(id_, vs);
    glAttachShader(id_, fs);
    glLinkProgram(id_);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      glGetProgramInfoLog(id_, sizeof(log), nullptr, log);
      glDeleteProgram(id_);
      throw ResourceError(std::string("OpenGL: shader link failed: ") + log);
    }
  }
  ~GlProgram() { glDeleteProgram(id_); }
  GlProgram(const GlProgram&) = delete;  // NOTE: owns a GL program name.
  GlProgram& operator=(const GlProgram&) = delete;
  GLuint id() const { return id_; }
  GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }

 private:
  static GLuint compile(GLenum type, const char* src) {
    const GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      glGetShaderInfoLog(s, sizeof(log), nullptr, log);
      glDeleteShader(s);
      throw ResourceError(std::string("OpenGL: shader compilation failed: ") + log);
    }
    return s;
  }
  GLuint id_ = 0;
};

/// The OSMesa context and the client buffer of its default framebuffer.
class OsMesaContext {
 public:
  OsMesaContext(int width, int height)
      : width_(width), height_(height), buffer_(static_cast<size_t>(width) * height * 4) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           4,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           5,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_)
      throw ResourceError(
          "OSMesa: cannot create an OpenGL 4.5 core-profile context (is Mesa's llvmpipe "
          "driver installed? GALLIUM_DRIVER must not force softpipe)");
    makeCurrent();
  }
  ~OsMesaContext() { OSMesaDestroyContext(ctx_); }
  OsMesaContext(const OsMesaContext&) = delete;  // NOTE: owns the OSMesa context.
  OsMesaContext& operator=(const OsMesaContext&) = delete;
  void makeCurrent() {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
      throw ResourceError("OSMesa: cannot make the context current");
  }

 private:
  int width_, height_;
  std::vector<uint8_t> buffer_;
  OSMesaContext ctx_ = nullptr;
};

const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_view_proj;
out vec3 v_normal;
out vec3 v_pos;
void main() {
  v_normal = a_normal;
  v_pos = a_pos;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";

const char* kFragmentShader = R"(#version 450 core
in vec3 v_normal;
in vec3 v_pos;
uniform vec3 u_color;
uniform vec3 u_color_top;
uniform vec2 u_z_range;
uniform int u_tint;
uniform vec3 u_key;
uniform vec3 u_fill;
uniform float u_ambient;
uniform float u_diffuse;
uniform float u_alpha;
uniform float u_backface_dim;
uniform int u_clip;
uniform vec3 u_clip_min;
uniform vec3 u_clip_max;
out vec4 frag_color;
void main() {
  if (u_clip != 0 && (any(lessThan(v_pos, u_clip_min)) || any(greaterThan(v_pos, u_clip_max))))
    discard;
  vec3 n = length(v_normal) > 1e-20 ? normalize(v_normal) : u_key;
  if (!gl_FrontFacing) n = -n;  // two-sided: open meshes and cut surfaces stay lit
  vec3 c = u_color;
  if (u_tint != 0) {
    float t = clamp((v_pos.z - u_z_range.x) / max(u_z_range.y - u_z_range.x, 1e-6), 0.0, 1.0);
    c = mix(u_color, u_color_top, t);
  }
  float light = u_ambient + u_diffuse * (max(dot(n, u_key), 0.0) + 0.35 * max(dot(n, u_fill), 0.0));
  if (!gl_FrontFacing) light *= u_backface_dim;  // insides of clipped solids read as insides
  frag_color = vec4(min(c * light, vec3(1.0)), u_alpha);
}
)";

/// Interleaved position/normal per triangle corner; normals averaged over incident faces whose
/// normals are within `crease_deg` of the corner's face (so box edges stay sharp).
std::vector<float> cornerAttributes(const TriangleMesh& m, double crease_deg) {
  const size_t nf = m.triangles.size();
  std::vector<Eigen::Vector3d> fn(nf), fu(nf);
  std::vector<std::vector<uint32_t>> incident(m.vertices_m.size());
  for (size_t f = 0; f < nf; ++f) {
    const auto& t = m.triangles[f];
    fn[f] =
        (m.vertices_m[t[1]] - m.vertices_m[t[0]]).cross(m.vertices_m[t[2]] - m.vertices_m[t[0]]);
    const double len = fn[f].norm();
    fu[f] = len > 0 ? Eigen::Vector3d(fn[f] / len) : Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c) incident[t[c]].push_back(static_cast<uint32_t>(f));
  }
  const double cos_crease = std::cos(crease_deg * M_PI / 180.0);
  std::vector<float> out;
  out.reserve(nf * 18);
  for (size_t f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const uint32_t v = m.triangles[f][c];
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      for (uint32_t g : incident[v])
        if (fu[f].dot(fu[g]) >= cos_crease) n += fn[g];
      if (n.squaredNorm() == 0) n = fn[f];
      const Eigen::Vector3d& p = m.vertices_m[v];
      for (double x : {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()})
        out.push_back(static_cast<float>(x));
    }
  return out;
}

Eigen::Matrix4f viewProjection(const Camera& cam, double aspect, Eigen::Vector3d* forward,
                               Eigen::Vector3d* right, Eigen::Vector3d* up) {
  const Eigen::Vector3d eye = cam.eye_m();
  const Eigen::Vector3d f = (cam.target_m - eye).normalized();
  Eigen::Vector3d world_up = Eigen::Vector3d::UnitZ();
  if (std::abs(f.dot(world_up)) > 0.9999) world_up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d r = f.cross(world_up).normalized();
  const Eigen::Vector3d u = r.cross(f);
  *forward = f;
  *right = r;
  *up = u;
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = r.transpose();
  view.block<1, 3>(1, 0) = u.transpose();
  view.block<1, 3>(2, 0) = -f.transpose();
  view(0, 3) = -r.dot(eye);
  view(1, 3) = -u.dot(eye);
  view(2, 3) = f.dot(eye);
  const double near_m = std::max(1e-3, cam.distance_m * 1e-3), far_m = cam.distance_m * 10 + 100;
  const double t = 1.0 / std::tan(cam.fov_y_deg * M_PI / 360.0);
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  proj(0, 0) = t / aspect;
  proj(1, 1) = t;
  proj(2, 2) = -(far_m + near_m) / (far_m - near_m);
  proj(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  proj(3, 2) = -1.0;
  return (proj * view).cast<float>();
}

}  // namespace

Eigen::Vector3d Camera::eye_m() const {
  const double az = azimuth_deg * M_PI / 180.0, el = elevation_deg * M_PI / 180.0;
  return target_m + distance_m * Eigen::Vector3d(std::cos(el) * std::cos(az),
                                                 std::cos(el) * std::sin(az), std::sin(el));
}

void Camera::validate() const {
  if (!target_m.allFinite()) throw InputError("camera: target must be finite");
  if (!std::isfinite(azimuth_deg)) throw InputError("camera: azimuth must be finite");
  if (!(elevation_deg > -90.0 && elevation_deg < 90.0))
    throw InputError("camera: elevation " + std::to_string(elevation_deg) +
                     " deg must be in (-90, 90)");
  if (!(distance_m > 0.0) || !std::isfinite(distance_m))
    throw InputError("camera: distance " + std::to_string(distance_m) + " m must be > 0");
  if (!(fov_y_deg > 1.0 && fov_y_deg < 170.0))
    throw InputError("camera: field of view must be in (1, 170) deg");
}

struct OffscreenRenderer::Impl {
  // Declaration order matters: the context outlives every GL object (members are destroyed in
  // reverse order), and ~Impl makes it current first.
  OsMesaContext context;
  int width, height, samples = 1;
  GlProgram program{kVertexShader, kFragmentShader};
  GlFramebuffer draw_fbo, resolve_fbo;
  GlRenderbuffer draw_color, draw_depth, resolve_color;

  Impl(int w, int h, int requested_samples) : context(w, h), width(w), height(h) {
    GLint max_samples = 1, max_rb = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
    if (w > max_rb || h > max_rb)
      throw InputError("render size " + std::to_string(w) + "x" + std::to_string(h) +
                       " exceeds the driver's maximum " + std::to_string(max_rb));
    samples = std::max(1, std::min(requested_samples, static_cast<int>(max_samples)));
    const GLsizei gl_samples = samples > 1 ? samples : 0;  // 0 = exact pixel-centre sampling
    glBindRenderbuffer(GL_RENDERBUFFER, draw_color.id());
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, gl_samples, GL_RGBA8, w, h);
    glBindRenderbuffer(GL_RENDERBUFFER, draw_depth.id());
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, gl_samples, GL_DEPTH_COMPONENT24, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              draw_color.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              draw_depth.id());
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw ResourceError("OpenGL: multisampled framebuffer incomplete");
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_color.id());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              resolve_color.id());
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw ResourceError("OpenGL: resolve framebuffer incomplete");
    checkGl("framebuffer setup");
  }
  ~Impl() {
    try {
      context.makeCurrent();
    } catch (...) {  // nothing sensible to do while destroying
    }
  }
  Impl(const Impl&) = delete;  // NOTE: owns the GL context.
  Impl& operator=(const Impl&) = delete;

  static void checkGl(const char* where) {
    const GLenum e = glGetError();
    if (e != GL_NO_ERROR)
      throw ResourceError(std::string("OpenGL error 0x") + [e] {
        char buf[16];
        std::snprintf(buf, sizeof(buf), "%04x", e);
        return std::string(buf);
      }() + " during " + where);
  }
};

OffscreenRenderer::OffscreenRenderer(int width, int height, int samples) {
  if (width < 1 || width > 8192 || height < 1 || height > 8192)
    throw InputError("render size " + std::to_string(width) + "x" + std::to_string(height) +
                     " must be within 1..8192 pixels per side");
  if (samples < 1 || samples > 16)
    throw InputError("render samples " + std::to_string(samples) + " must be within 1..16");
  impl_ = std::make_unique<Impl>(width, height, samples);
}

OffscreenRenderer::~OffscreenRenderer() = default;

int OffscreenRenderer::samples() const { return impl_->samples; }
int OffscreenRenderer::width() const { return impl_->width; }
int OffscreenRenderer::height() const { return impl_->height; }

std::string OffscreenRenderer::glVersion() const {
  impl_->context.makeCurrent();
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return s ? s : "";
}

std::string OffscreenRenderer::glRenderer() const {
  impl_->context.makeCurrent();
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "";
}

Image OffscreenRenderer::render(const Scene& scene, const Camera& camera, const Shading& shading) {
  camera.validate();
  if (!(shading.ambient >= 0 && shading.diffuse >= 0 && shading.backface_dim >= 0))
    throw InputError("shading: ambient and diffuse must be >= 0");
  Impl& im = *impl_;
  im.context.makeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, im.draw_fbo.id());
  glViewport(0, 0, im.width, im.height);
  glClearColor(scene.background.x(), scene.background.y(), scene.background.z(), 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  if (scene.cull_backfaces) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
  } else {
    glDisable(GL_CULL_FACE);
  }
  if (im.samples > 1) glEnable(GL_MULTISAMPLE);

  Eigen::Vector3d f, r, u;
  const Eigen::Matrix4f vp =
      viewProjection(camera, static_cast<double>(im.width) / im.height, &f, &r, &u);
  const Eigen::Vector3f key = (-1.0 * f + 0.8 * u - 0.5 * r).normalized().cast<float>();
  const Eigen::Vector3f fill = (-0.5 * f - 0.3 * u + 0.8 * r).normalized().cast<float>();
  glUseProgram(im.program.id());
  glUniformMatrix4fv(im.program.uniform("u_view_proj"), 1, GL_FALSE, vp.data());  // column-major
  glUniform3f(im.program.uniform("u_key"), key.x(), key.y(), key.z());
  glUniform3f(im.program.uniform("u_fill"), fill.x(), fill.y(), fill.z());
  glUniform1f(im.program.uniform("u_ambient"), shading.ambient);
  glUniform1f(im.program.uniform("u_diffuse"), shading.diffuse);
  glUniform1f(im.program.uniform("u_backface_dim"), shading.backface_dim);

  const Eigen::Vector3f clip_min = scene.clip_box.min.cast<float>();
  const Eigen::Vector3f clip_max = scene.clip_box.max.cast<float>();
  glUniform3f(im.program.uniform("u_clip_min"), clip_min.x(), clip_min.y(), clip_min.z());
  glUniform3f(im.program.uniform("u_clip_max"), clip_max.x(), clip_max.y(), clip_max.z());
  auto draw = [&](const DrawItem& item, float alpha) {
    const std::vector<float> attrs = cornerAttributes(item.mesh, item.crease_deg);
    GlVertexArray vao;
    GlBuffer vbo;
    glBindVertexArray(vao.id());
    glBindBuffer(GL_ARRAY_BUFFER, vbo.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(attrs.size() * sizeof(float)),
                 attrs.data(), GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    glUniform3f(im.program.uniform("u_color"), item.color.x(), item.color.y(), item.color.z());
    glUniform3f(im.program.uniform("u_color_top"), item.color_top.x(), item.color_top.y(),
                item.color_top.z());
    glUniform2f(im.program.uniform("u_z_range"), item.z_range_m.x(), item.z_range_m.y());
    glUniform1i(im.program.uniform("u_tint"), item.height_tint ? 1 : 0);
    glUniform1i(im.program.uniform("u_clip"), scene.use_clip_box && item.clip ? 1 : 0);
    glUniform1f(im.program.uniform("u_alpha"), alpha);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(attrs.size() / 6));
    glBindVertexArray(0);
  };
  for (const DrawItem& item : scene.items)
    if (!item.mesh.empty()) draw(item, 1.0f);
  // X-ray pass: only where something opaque is in front (depth greater), front faces only (so a
  // closed item never ghosts over itself), blended; the framebuffer's alpha stays 1.
  glDepthFunc(GL_GREATER);
  glDepthMask(GL_FALSE);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  for (const DrawItem& item : scene.items)
    if (!item.mesh.empty() && item.xray_alpha > 0) draw(item, std::min(item.xray_alpha, 1.0f));
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  Impl::checkGl("drawing");

  glBindFramebuffer(GL_READ_FRAMEBUFFER, im.draw_fbo.id());
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, im.resolve_fbo.id());
  glBlitFramebuffer(0, 0, im.width, im.height, 0, 0, im.width, im.height, GL_COLOR_BUFFER_BIT,
                    GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, im.resolve_fbo.id());
  Image img;
  img.width = im.width;
  img.height = im.height;
  std::vector<uint8_t> bottom_up(static_cast<size_t>(im.width) * im.height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, im.width, im.height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  glFinish();
  Impl::checkGl("read-back");
  img.rgba.resize(bottom_up.size());
  const size_t row = static_cast<size_t>(im.width) * 4;
  for (int y = 0; y < im.height; ++y)  // GL rows start at the bottom; Image rows at the top
    std::memcpy(img.rgba.data() + y * row, bottom_up.data() + (im.height - 1 - y) * row, row);
  return img;
}

}  // namespace rmpbench
