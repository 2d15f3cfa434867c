#include "renderer/render/frame_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <string>

#include "renderer/gl/gl_functions.h"
#include "renderer/render/gl_projection.h"

namespace sfsat {
namespace {
// Attribute locations shared by the shaders and the VAO.
constexpr GLuint kPositionAttrib = 0;
constexpr GLuint kNormalAttrib = 1;
constexpr GLuint kColorAttrib = 2;
constexpr GLuint kUvAttrib = 3;
constexpr GLuint kLabelAttrib = 4;

// The vertex color is linearized per vertex (the albedo is interpolated in
// linear light), saving three pow() per fragment.
constexpr const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 a_position_in_world;
layout(location = 1) in vec3 a_normal_in_world;
layout(location = 2) in vec3 a_color_srgb;
layout(location = 3) in vec2 a_uv;
layout(location = 4) in uint a_label;
uniform mat4 u_clip_from_world;
out vec3 v_normal_in_world;
out vec3 v_albedo_linear;
out vec2 v_uv;
flat out uint v_label;
vec3 SrgbToLinear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}
void main() {
  gl_Position = u_clip_from_world * vec4(a_position_in_world, 1.0);
  v_normal_in_world = a_normal_in_world;
  v_albedo_linear = SrgbToLinear(clamp(a_color_srgb, 0.0, 1.0));
  v_uv = a_uv;
  v_label = a_label;
}
)";

// Location 0: color (sRGB-encoded RGBA8). 1: part label (R8UI). 2: depth in mm
// along the optical axis (R16UI): clip w is camera Z, so Z = 1 / gl_FragCoord.w
// exactly at the pixel centre. Specialised by a preamble (FragmentShaderSource):
// TEXTURED (0/1) and NUM_LIGHTS (a compile-time loop bound); llvmpipe runs this
// on 4x4 blocks of every rasterized triangle, so each instruction counts.
constexpr const char* kFragmentShaderBody = R"(
in vec3 v_normal_in_world;
in vec3 v_albedo_linear;
in vec2 v_uv;
flat in uint v_label;
#if TEXTURED
uniform sampler2D u_texture;  // GL_SRGB8: sampling returns linear values
#endif
uniform float u_ambient;
#if NUM_LIGHTS > 0
uniform vec3 u_light_dirs[NUM_LIGHTS];
uniform float u_light_intensities[NUM_LIGHTS];
#endif
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_label;
layout(location = 2) out uint o_depth_mm;
vec3 LinearToSrgb(vec3 c) {
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}
void main() {
#if TEXTURED
  vec3 albedo = texture(u_texture, v_uv).rgb * v_albedo_linear;
#else
  vec3 albedo = v_albedo_linear;
#endif
  float irradiance = u_ambient;
#if NUM_LIGHTS > 0
  float len = length(v_normal_in_world);
  vec3 n = len > 0.0 ? v_normal_in_world / len : vec3(0.0);
  for (int i = 0; i < NUM_LIGHTS; ++i) {
    irradiance += u_light_intensities[i] * max(dot(n, u_light_dirs[i]), 0.0);
  }
#endif
  o_color = vec4(LinearToSrgb(clamp(albedo * irradiance, 0.0, 1.0)), 1.0);
  o_label = v_label;
  o_depth_mm = uint(clamp(round(1000.0 / gl_FragCoord.w), 1.0, 65535.0));
}
)";

std::string FragmentShaderSource(bool textured, int num_lights) {
  return "#version 450 core\n#define TEXTURED " + std::to_string(textured ? 1 : 0) +
         "\n#define NUM_LIGHTS " + std::to_string(num_lights) + "\n" + kFragmentShaderBody;
}

Status CheckGlError(const GlFunctions& gl, const char* where) {
  const GLenum error = gl.glGetError();
  if (error == GL_NO_ERROR) return Status::Ok();
  return Status::Error(std::string("FrameRenderer: ") + where + ": " + GlErrorName(error));
}

StatusOr<GLuint> CompileShader(const GlFunctions& gl, GLenum type, const char* source) {
  const GLuint shader = gl.glCreateShader(type);
  gl.glShaderSource(shader, 1, &source, nullptr);
  gl.glCompileShader(shader);
  GLint ok = 0;
  gl.glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    gl.glGetShaderInfoLog(shader, sizeof(log) - 1, nullptr, log);
    gl.glDeleteShader(shader);
    return Status::Error(std::string("FrameRenderer: shader compilation failed: ") + log);
  }
  return shader;
}

const char* FramebufferStatusName(GLenum status) {
  switch (status) {
    case GL_FRAMEBUFFER_COMPLETE:
      return "complete";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT:
      return "incomplete attachment";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
      return "missing attachment";
    case GL_FRAMEBUFFER_UNSUPPORTED:
      return "unsupported";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE:
      return "incomplete multisample";
    default:
      return "incomplete (other)";
  }
}

// True when every directed edge (a, b) of the triangles occurs exactly once and
// so does (b, a): the mesh is closed, 2-manifold along its edges and
// consistently oriented; and its signed volume is positive (outward normals).
bool IsClosedAndOutward(const AvatarMesh& mesh) {
  std::vector<uint64_t> edges;
  edges.reserve(3 * mesh.triangles.size());
  double six_volume = 0.0;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) return false;
      edges.push_back(a << 32 | b);
    }
    const Eigen::Vector3d p0 = mesh.positions[t[0]].cast<double>();
    const Eigen::Vector3d p1 = mesh.positions[t[1]].cast<double>();
    const Eigen::Vector3d p2 = mesh.positions[t[2]].cast<double>();
    six_volume += p0.dot(p1.cross(p2));
  }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;
  for (const uint64_t e : edges) {
    const uint64_t reverse = (e << 32) | (e >> 32);
    if (!std::binary_search(edges.begin(), edges.end(), reverse)) return false;
  }
  return six_volume > 0.0;
}

}  // namespace

// GL object names; 0 = not created.
struct FrameRenderer::GlState {
  GLuint untextured_program = 0;
  GLuint textured_program = 0;
  GLuint program = 0;                   // the one in use: untextured or textured (SetMesh)
  GLint clip_from_world_location = -1;  // of `program`
  GLuint vao = 0;
  GLuint dynamic_vbo = 0;  // positions then normals, rewritten every Render
  GLuint static_vbo = 0;   // colors, uvs, labels (SetMesh)
  GLuint index_buffer = 0;
  GLuint texture = 0;
  // Exact (single-sample) framebuffer: color, label, depth_mm, depth buffer.
  GLuint fbo = 0;
  GLuint color_texture = 0;
  GLuint label_texture = 0;
  GLuint depth_mm_texture = 0;
  GLuint depth_buffer = 0;
  // Multisampled color framebuffer (color_samples > 1).
  GLuint msaa_fbo = 0;
  GLuint msaa_color_buffer = 0;
  GLuint msaa_depth_buffer = 0;
};

Status LightingOptions::Check() const {
  if (!(ambient >= 0.0f) || !std::isfinite(ambient)) {
    return Status::Error("LightingOptions.ambient: expected a finite value >= 0, got " +
                         std::to_string(ambient));
  }
  if (static_cast<int>(lights.size()) > kMaxLights) {
    return Status::Error("LightingOptions.lights: at most " + std::to_string(kMaxLights) +
                         " lights, got " + std::to_string(lights.size()));
  }
  for (size_t i = 0; i < lights.size(); ++i) {
    const std::string field = "LightingOptions.lights[" + std::to_string(i) + "]";
    const float norm = lights[i].direction_to_light_in_world.norm();
    if (!(norm > 1e-6f) || !std::isfinite(norm)) {
      return Status::Error(field +
                           ".direction_to_light_in_world: expected a finite non-zero vector");
    }
    if (!(lights[i].intensity >= 0.0f) || !std::isfinite(lights[i].intensity)) {
      return Status::Error(field + ".intensity: expected a finite value >= 0");
    }
  }
  return Status::Ok();
}

Status RenderOptions::Check() const {
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    return Status::Error("RenderOptions.width/height: expected sizes in [1, 16384], got " +
                         std::to_string(width) + "x" + std::to_string(height));
  }
  if (color_samples < 1 || color_samples > 16) {
    return Status::Error("RenderOptions.color_samples: expected 1 (off) to 16, got " +
                         std::to_string(color_samples));
  }
  if (!(near_m > 0.0) || !(far_m > near_m) || !std::isfinite(far_m)) {
    return Status::Error("RenderOptions.near_m/far_m: expected 0 < near_m < far_m, got " +
                         std::to_string(near_m) + ", " + std::to_string(far_m));
  }
  for (int i = 0; i < 3; ++i) {
    if (!(background_rgb[i] >= 0.0f && background_rgb[i] <= 1.0f)) {
      return Status::Error("RenderOptions.background_rgb: expected values in [0, 1]");
    }
  }
  return lighting.Check().WithContext("RenderOptions.lighting");
}

FrameRenderer::FrameRenderer(const RenderOptions& options, std::unique_ptr<GlContext> context)
    : options_(options), context_(std::move(context)), gl_state_(std::make_unique<GlState>()) {}

FrameRenderer::~FrameRenderer() {
  if (!context_) return;
  context_->MakeCurrent();
  const GlFunctions& gl = context_->gl();
  GlState& s = *gl_state_;
  if (s.untextured_program) gl.glDeleteProgram(s.untextured_program);
  if (s.textured_program) gl.glDeleteProgram(s.textured_program);
  GLuint buffers[] = {s.dynamic_vbo, s.static_vbo, s.index_buffer};
  gl.glDeleteBuffers(3, buffers);
  if (s.vao) gl.glDeleteVertexArrays(1, &s.vao);
  GLuint textures[] = {s.texture, s.color_texture, s.label_texture, s.depth_mm_texture};
  gl.glDeleteTextures(4, textures);
  GLuint renderbuffers[] = {s.depth_buffer, s.msaa_color_buffer, s.msaa_depth_buffer};
  gl.glDeleteRenderbuffers(3, renderbuffers);
  GLuint framebuffers[] = {s.fbo, s.msaa_fbo};
  gl.glDeleteFramebuffers(2, framebuffers);
}

StatusOr<std::unique_ptr<FrameRenderer>> FrameRenderer::Create(const RenderOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check());
  SFSAT_ASSIGN_OR_RETURN(std::unique_ptr<GlContext> context,
                         GlContext::Create(options.backend, options.width, options.height));
  std::unique_ptr<FrameRenderer> renderer(new FrameRenderer(options, std::move(context)));
  SFSAT_RETURN_IF_ERROR(renderer->InitializeGl());
  return renderer;
}

StatusOr<unsigned> FrameRenderer::BuildProgram(bool textured) {
  const GlFunctions& gl = context_->gl();
  const auto& lights = options_.lighting.lights;
  const int num_lights = static_cast<int>(lights.size());
  const std::string fragment_source = FragmentShaderSource(textured, num_lights);
  SFSAT_ASSIGN_OR_RETURN(GLuint vs, CompileShader(gl, GL_VERTEX_SHADER, kVertexShader));
  SFSAT_ASSIGN_OR_RETURN(GLuint fs, CompileShader(gl, GL_FRAGMENT_SHADER, fragment_source.c_str()));
  const GLuint program = gl.glCreateProgram();
  gl.glAttachShader(program, vs);
  gl.glAttachShader(program, fs);
  gl.glLinkProgram(program);
  gl.glDeleteShader(vs);
  gl.glDeleteShader(fs);
  GLint linked = 0;
  gl.glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (!linked) {
    char log[2048] = {0};
    gl.glGetProgramInfoLog(program, sizeof(log) - 1, nullptr, log);
    gl.glDeleteProgram(program);
    return Status::Error(std::string("FrameRenderer: program link failed: ") + log);
  }
  gl.glUseProgram(program);
  if (textured) gl.glUniform1i(gl.glGetUniformLocation(program, "u_texture"), 0);
  gl.glUniform1f(gl.glGetUniformLocation(program, "u_ambient"), options_.lighting.ambient);
  if (num_lights > 0) {
    float dirs[3 * LightingOptions::kMaxLights] = {0};
    float intensities[LightingOptions::kMaxLights] = {0};
    for (int i = 0; i < num_lights; ++i) {
      const Eigen::Vector3f d = lights[i].direction_to_light_in_world.normalized();
      for (int k = 0; k < 3; ++k) dirs[3 * i + k] = d[k];
      intensities[i] = lights[i].intensity;
    }
    gl.glUniform3fv(gl.glGetUniformLocation(program, "u_light_dirs"), num_lights, dirs);
    gl.glUniform1fv(gl.glGetUniformLocation(program, "u_light_intensities"), num_lights,
                    intensities);
  }
  return program;
}

Status FrameRenderer::InitializeGl() {
  context_->MakeCurrent();
  const GlFunctions& gl = context_->gl();
  GlState& s = *gl_state_;
  const int w = options_.width, h = options_.height;

  // Programs: untextured and textured (SetMesh picks one).
  for (const bool textured : {false, true}) {
    SFSAT_ASSIGN_OR_RETURN(const GLuint program, BuildProgram(textured));
    (textured ? s.textured_program : s.untextured_program) = program;
  }
  s.program = s.untextured_program;
  s.clip_from_world_location = gl.glGetUniformLocation(s.program, "u_clip_from_world");
  gl.glUseProgram(s.program);

  // Vertex state.
  gl.glGenVertexArrays(1, &s.vao);
  gl.glBindVertexArray(s.vao);
  GLuint buffers[3];
  gl.glGenBuffers(3, buffers);
  s.dynamic_vbo = buffers[0];
  s.static_vbo = buffers[1];
  s.index_buffer = buffers[2];

  // A 1x1 white texture until SetMesh brings a real one.
  gl.glGenTextures(1, &s.texture);
  gl.glActiveTexture(GL_TEXTURE0);
  gl.glBindTexture(GL_TEXTURE_2D, s.texture);
  const unsigned char white[4] = {255, 255, 255, 255};
  gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8, 1, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, white);
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);

  // Exact framebuffer.
  auto make_texture = [&](GLenum internal_format, GLenum format, GLenum type) {
    GLuint tex = 0;
    gl.glGenTextures(1, &tex);
    gl.glBindTexture(GL_TEXTURE_2D, tex);
    gl.glTexImage2D(GL_TEXTURE_2D, 0, internal_format, w, h, 0, format, type, nullptr);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    return tex;
  };
  s.color_texture = make_texture(GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE);
  s.label_texture = make_texture(GL_R8UI, GL_RED_INTEGER, GL_UNSIGNED_BYTE);
  s.depth_mm_texture = make_texture(GL_R16UI, GL_RED_INTEGER, GL_UNSIGNED_SHORT);
  gl.glBindTexture(GL_TEXTURE_2D, s.texture);
  gl.glGenRenderbuffers(1, &s.depth_buffer);
  gl.glBindRenderbuffer(GL_RENDERBUFFER, s.depth_buffer);
  gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
  gl.glGenFramebuffers(1, &s.fbo);
  gl.glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  gl.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, s.color_texture,
                            0);
  gl.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, s.label_texture,
                            0);
  gl.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_TEXTURE_2D, s.depth_mm_texture,
                            0);
  gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                               s.depth_buffer);
  GLenum fb_status = gl.glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (fb_status != GL_FRAMEBUFFER_COMPLETE) {
    return Status::Error(std::string("FrameRenderer: label/depth framebuffer is ") +
                         FramebufferStatusName(fb_status));
  }

  if (options_.color_samples > 1) {
    GLint max_samples = 0;
    gl.glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (options_.color_samples > max_samples) {
      return Status::Error("RenderOptions.color_samples: " +
                           std::to_string(options_.color_samples) + " exceeds GL_MAX_SAMPLES " +
                           std::to_string(max_samples) + " of " + context_->renderer_name());
    }
    GLuint rbs[2];
    gl.glGenRenderbuffers(2, rbs);
    s.msaa_color_buffer = rbs[0];
    s.msaa_depth_buffer = rbs[1];
    gl.glBindRenderbuffer(GL_RENDERBUFFER, s.msaa_color_buffer);
    gl.glRenderbufferStorageMultisample(GL_RENDERBUFFER, options_.color_samples, GL_RGBA8, w, h);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, s.msaa_depth_buffer);
    gl.glRenderbufferStorageMultisample(GL_RENDERBUFFER, options_.color_samples,
                                        GL_DEPTH_COMPONENT24, w, h);
    gl.glGenFramebuffers(1, &s.msaa_fbo);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, s.msaa_fbo);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                 s.msaa_color_buffer);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                 s.msaa_depth_buffer);
    fb_status = gl.glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (fb_status != GL_FRAMEBUFFER_COMPLETE) {
      return Status::Error("RenderOptions.color_samples: a " +
                           std::to_string(options_.color_samples) +
                           "-sample color framebuffer is " + FramebufferStatusName(fb_status));
    }
    const GLenum draw_color_only[] = {GL_COLOR_ATTACHMENT0};
    gl.glDrawBuffers(1, draw_color_only);
  }
  gl.glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  gl.glViewport(0, 0, w, h);
  gl.glEnable(GL_DEPTH_TEST);
  gl.glDepthFunc(GL_LESS);
  gl.glDisable(GL_CULL_FACE);  // until SetMesh finds the mesh closed (cull_back_faces)
  rgba_.create(h, w, CV_8UC4);
  return CheckGlError(gl, "initialization");
}

Status FrameRenderer::SetMesh(const AvatarMesh& mesh, const std::vector<BodyPart>& vertex_parts) {
  const size_t n = mesh.positions.size();
  if (n == 0 || mesh.triangles.empty()) {
    return Status::Error("FrameRenderer::SetMesh: the mesh has no vertices or no triangles");
  }
  if (vertex_parts.size() != n) {
    return Status::Error("FrameRenderer::SetMesh: vertex_parts has " +
                         std::to_string(vertex_parts.size()) + " entries, expected " +
                         std::to_string(n) + " (one per vertex)");
  }
  if (!mesh.colors.empty() && mesh.colors.size() != n) {
    return Status::Error("FrameRenderer::SetMesh: mesh.colors has " +
                         std::to_string(mesh.colors.size()) + " entries, expected " +
                         std::to_string(n) + " or 0");
  }
  if (!mesh.uvs.empty() && mesh.uvs.size() != n) {
    return Status::Error("FrameRenderer::SetMesh: mesh.uvs has " + std::to_string(mesh.uvs.size()) +
                         " entries, expected " + std::to_string(n) + " or 0");
  }
  if (!mesh.texture.empty() && mesh.texture.type() != CV_8UC3) {
    return Status::Error("FrameRenderer::SetMesh: mesh.texture must be CV_8UC3 (BGR)");
  }
  if (!mesh.texture.empty() && mesh.uvs.empty()) {
    return Status::Error("FrameRenderer::SetMesh: mesh.texture is set but mesh.uvs is empty");
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (uint32_t i : mesh.triangles[t]) {
      if (i >= n) {
        return Status::Error("FrameRenderer::SetMesh: mesh.triangles[" + std::to_string(t) +
                             "] has vertex index " + std::to_string(i) +
                             " >= " + std::to_string(n) + " vertices");
      }
    }
  }
  std::vector<uint8_t> labels(n);
  for (size_t i = 0; i < n; ++i) {
    const int part = static_cast<int>(vertex_parts[i]);
    if (part < 0 || part > kNumBodyParts) {
      return Status::Error("FrameRenderer::SetMesh: vertex_parts[" + std::to_string(i) +
                           "] = " + std::to_string(part) + " is not a BodyPart id");
    }
    labels[i] = static_cast<uint8_t>(part);
  }

  context_->MakeCurrent();
  const GlFunctions& gl = context_->gl();
  GlState& s = *gl_state_;
  gl.glBindVertexArray(s.vao);

  // Static attributes: colors | uvs | labels.
  const std::vector<Eigen::Vector3f> white_colors =
      mesh.colors.empty() ? std::vector<Eigen::Vector3f>(n, Eigen::Vector3f::Ones())
                          : std::vector<Eigen::Vector3f>();
  const std::vector<Eigen::Vector3f>& colors = mesh.colors.empty() ? white_colors : mesh.colors;
  const size_t colors_bytes = n * sizeof(Eigen::Vector3f);
  const size_t uvs_bytes = mesh.uvs.size() * sizeof(Eigen::Vector2f);
  gl.glBindBuffer(GL_ARRAY_BUFFER, s.static_vbo);
  gl.glBufferData(GL_ARRAY_BUFFER, colors_bytes + uvs_bytes + n, nullptr, GL_STATIC_DRAW);
  gl.glBufferSubData(GL_ARRAY_BUFFER, 0, colors_bytes, colors.data());
  if (uvs_bytes) gl.glBufferSubData(GL_ARRAY_BUFFER, colors_bytes, uvs_bytes, mesh.uvs.data());
  gl.glBufferSubData(GL_ARRAY_BUFFER, colors_bytes + uvs_bytes, n, labels.data());
  gl.glVertexAttribPointer(kColorAttrib, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  gl.glEnableVertexAttribArray(kColorAttrib);
  if (uvs_bytes) {
    gl.glVertexAttribPointer(kUvAttrib, 2, GL_FLOAT, GL_FALSE, 0,
                             reinterpret_cast<const void*>(colors_bytes));
    gl.glEnableVertexAttribArray(kUvAttrib);
  } else {
    gl.glDisableVertexAttribArray(kUvAttrib);
    gl.glVertexAttrib2f(kUvAttrib, 0.0f, 0.0f);  // samples the white texel
  }
  gl.glVertexAttribIPointer(kLabelAttrib, 1, GL_UNSIGNED_BYTE, 0,
                            reinterpret_cast<const void*>(colors_bytes + uvs_bytes));
  gl.glEnableVertexAttribArray(kLabelAttrib);

  // Dynamic attributes: positions | normals.
  const size_t vec3_bytes = n * sizeof(Eigen::Vector3f);
  gl.glBindBuffer(GL_ARRAY_BUFFER, s.dynamic_vbo);
  gl.glBufferData(GL_ARRAY_BUFFER, 2 * vec3_bytes, nullptr, GL_STREAM_DRAW);
  gl.glVertexAttribPointer(kPositionAttrib, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  gl.glEnableVertexAttribArray(kPositionAttrib);
  gl.glVertexAttribPointer(kNormalAttrib, 3, GL_FLOAT, GL_FALSE, 0,
                           reinterpret_cast<const void*>(vec3_bytes));
  gl.glEnableVertexAttribArray(kNormalAttrib);

  // Indices (the element buffer binding is VAO state).
  gl.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, s.index_buffer);
  gl.glBufferData(GL_ELEMENT_ARRAY_BUFFER, mesh.triangles.size() * 3 * sizeof(uint32_t),
                  mesh.triangles.data(), GL_STATIC_DRAW);

  // Texture: rows uploaded top row first, so texture t = 0 is the image's top
  // row and glTF's uv (v down) samples it directly.
  gl.glActiveTexture(GL_TEXTURE0);
  gl.glBindTexture(GL_TEXTURE_2D, s.texture);
  gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (mesh.texture.empty()) {
    const unsigned char white[3] = {255, 255, 255};
    gl.glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8, 1, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, white);
  } else {
    const cv::Mat texture = mesh.texture.isContinuous() ? mesh.texture : mesh.texture.clone();
    gl.glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8, texture.cols, texture.rows, 0, GL_BGR,
                    GL_UNSIGNED_BYTE, texture.data);
  }
  s.program = mesh.texture.empty() ? s.untextured_program : s.textured_program;
  s.clip_from_world_location = gl.glGetUniformLocation(s.program, "u_clip_from_world");

  // Culling: counter-clockwise seen from outside is clockwise in this window
  // space (gl_projection.h).
  cull_back_faces_ = options_.cull_back_faces && IsClosedAndOutward(mesh);
  if (cull_back_faces_) {
    gl.glFrontFace(GL_CW);
    gl.glCullFace(GL_BACK);
    gl.glEnable(GL_CULL_FACE);
  } else {
    gl.glDisable(GL_CULL_FACE);
  }
  num_vertices_ = static_cast<int>(n);
  num_indices_ = static_cast<int>(mesh.triangles.size() * 3);
  return CheckGlError(gl, "SetMesh");
}

Status FrameRenderer::Render(const Camera& camera,
                             const std::vector<Eigen::Vector3f>& positions_in_world,
                             const std::vector<Eigen::Vector3f>& normals_in_world,
                             RenderedView* out) {
  if (num_vertices_ == 0) return Status::Error("FrameRenderer::Render: SetMesh was not called");
  const CameraIntrinsics& intr = camera.intrinsics;
  if (intr.width != options_.width || intr.height != options_.height) {
    return Status::Error("FrameRenderer::Render: camera '" + camera.name + "' is " +
                         std::to_string(intr.width) + "x" + std::to_string(intr.height) +
                         ", the renderer was created for " + std::to_string(options_.width) + "x" +
                         std::to_string(options_.height));
  }
  if (intr.HasDistortion()) {
    return Status::Error("FrameRenderer::Render: camera '" + camera.name +
                         "' has non-zero distortion (k1 k2 p1 p2 k3); only pinhole cameras "
                         "are supported");
  }
  if (!(intr.fx > 0.0) || !(intr.fy > 0.0)) {
    return Status::Error("FrameRenderer::Render: camera '" + camera.name +
                         "' needs fx > 0 and fy > 0");
  }
  const size_t n = static_cast<size_t>(num_vertices_);
  if (positions_in_world.size() != n || normals_in_world.size() != n) {
    return Status::Error("FrameRenderer::Render: got " + std::to_string(positions_in_world.size()) +
                         " positions and " + std::to_string(normals_in_world.size()) +
                         " normals, the mesh has " + std::to_string(n) + " vertices");
  }

  context_->MakeCurrent();
  const GlFunctions& gl = context_->gl();
  const GlState& s = *gl_state_;
  const int w = options_.width, h = options_.height;

  const Eigen::Matrix4f clip_from_world =
      (GlClipFromCamera(intr, options_.near_m, options_.far_m) * camera.cam_from_world.ToMatrix())
          .cast<float>();
  gl.glUseProgram(s.program);
  gl.glUniformMatrix4fv(s.clip_from_world_location, 1, GL_FALSE, clip_from_world.data());
  gl.glBindVertexArray(s.vao);
  const size_t vec3_bytes = n * sizeof(Eigen::Vector3f);
  gl.glBindBuffer(GL_ARRAY_BUFFER, s.dynamic_vbo);
  gl.glBufferSubData(GL_ARRAY_BUFFER, 0, vec3_bytes, positions_in_world.data());
  gl.glBufferSubData(GL_ARRAY_BUFFER, vec3_bytes, vec3_bytes, normals_in_world.data());

  const float background[4] = {options_.background_rgb[0], options_.background_rgb[1],
                               options_.background_rgb[2], 1.0f};
  const GLuint zero[4] = {0, 0, 0, 0};
  const float far_depth = 1.0f;
  const bool msaa = options_.color_samples > 1;

  // Exact pass: label + depth_mm (+ color when MSAA is off).
  gl.glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  const GLenum exact_buffers[] = {static_cast<GLenum>(msaa ? GL_NONE : GL_COLOR_ATTACHMENT0),
                                  GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  gl.glDrawBuffers(3, exact_buffers);
  if (!msaa) gl.glClearBufferfv(GL_COLOR, 0, background);
  gl.glClearBufferuiv(GL_COLOR, 1, zero);
  gl.glClearBufferuiv(GL_COLOR, 2, zero);
  gl.glClearBufferfv(GL_DEPTH, 0, &far_depth);
  gl.glDrawElements(GL_TRIANGLES, num_indices_, GL_UNSIGNED_INT, nullptr);

  if (msaa) {
    // Multisampled color pass, resolved into the exact framebuffer's color.
    gl.glBindFramebuffer(GL_FRAMEBUFFER, s.msaa_fbo);
    gl.glClearBufferfv(GL_COLOR, 0, background);
    gl.glClearBufferfv(GL_DEPTH, 0, &far_depth);
    gl.glDrawElements(GL_TRIANGLES, num_indices_, GL_UNSIGNED_INT, nullptr);
    gl.glBindFramebuffer(GL_READ_FRAMEBUFFER, s.msaa_fbo);
    gl.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, s.fbo);
    const GLenum color_only[] = {GL_COLOR_ATTACHMENT0};
    gl.glDrawBuffers(1, color_only);
    gl.glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  }

  // Readback. GL row j is OpenCV row j (gl_projection.h): no flip.
  auto prepare = [&](cv::Mat* m, int type) {
    if (!m->isContinuous()) m->release();  // glReadPixels needs packed rows
    m->create(h, w, type);
  };
  prepare(&out->color_bgr, CV_8UC3);
  prepare(&out->labels, CV_8UC1);
  prepare(&out->mask, CV_8UC1);
  prepare(&out->depth_mm, CV_16UC1);
  gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data);
  gl.glReadBuffer(GL_COLOR_ATTACHMENT1);
  gl.glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_BYTE, out->labels.data);
  gl.glReadBuffer(GL_COLOR_ATTACHMENT2);
  gl.glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_SHORT, out->depth_mm.data);
  SFSAT_RETURN_IF_ERROR(CheckGlError(gl, "Render"));
  cv::cvtColor(rgba_, out->color_bgr, cv::COLOR_RGBA2BGR);
  cv::threshold(out->labels, out->mask, 0, 255, cv::THRESH_BINARY);
  return Status::Ok();
}

}  // namespace sfsat
