#include "render/renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "models/kinematics.h"
#include "render/gl_context.h"
#include "render/silhouette_raster.h"
#include "render/skinning.h"
#include "util/error.h"

namespace sleight {
namespace {

constexpr const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 position_in_world;
layout(location = 1) in vec3 normal_in_world;
layout(location = 2) in vec2 uv_in;
layout(location = 3) in float part_in;
uniform mat4 clip_from_world;
uniform mat3 cam_from_world_rotation;
out vec3 normal_in_cam;
out vec2 uv;
flat out float part;
void main() {
  gl_Position = clip_from_world * vec4(position_in_world, 1.0);
  normal_in_cam = cam_from_world_rotation * normal_in_world;
  uv = uv_in;
  part = part_in;
}
)";

// Outputs by location: 0 colour, 1 grey, 2 part label, 3 mask.
constexpr const char* kFragmentShader = R"(#version 450 core
in vec3 normal_in_cam;
in vec2 uv;
flat in float part;
uniform vec3 light_in_cam;
uniform float ambient;
uniform float intensity;
uniform vec3 skin_rgb;
uniform bool use_texture;
uniform sampler2D albedo_texture;
uniform vec3 albedo_gain;
layout(location = 0) out vec4 out_color;
layout(location = 1) out float out_grey;
layout(location = 2) out float out_label;
layout(location = 3) out float out_mask;
void main() {
  vec3 n = normalize(normal_in_cam);
  float diffuse = max(dot(n, light_in_cam), 0.0);
  vec3 albedo = (use_texture ? texture(albedo_texture, uv).rgb : skin_rgb) * albedo_gain;
  vec3 c = clamp(albedo * (ambient + intensity * diffuse), 0.0, 1.0);
  out_color = vec4(c, 1.0);
  out_grey = dot(c, vec3(0.299, 0.587, 0.114));
  out_label = part / 255.0;
  out_mask = 1.0;
}
)";

// The silhouette alone: positions in, constant out.
constexpr const char* kMaskVertexShader = R"(#version 450 core
layout(location = 0) in vec3 position_in_world;
uniform mat4 clip_from_world;
void main() { gl_Position = clip_from_world * vec4(position_in_world, 1.0); }
)";

constexpr const char* kMaskFragmentShader = R"(#version 450 core
layout(location = 0) out float out_mask;
void main() { out_mask = 1.0; }
)";

constexpr int kNumAttachments = 4;
constexpr GLenum kInternalFormats[kNumAttachments] = {GL_RGBA8, GL_R8, GL_R8, GL_R8};

GLuint CompileShader(GLenum type, const char* source) {
  GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw ResourceError(std::string("shader compilation failed: ") + log);
  }
  return shader;
}

GLuint LinkProgram(const char* vertex, const char* fragment) {
  const GLuint vs = CompileShader(GL_VERTEX_SHADER, vertex);
  const GLuint fs = CompileShader(GL_FRAGMENT_SHADER, fragment);
  GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    throw ResourceError(std::string("shader link failed: ") + log);
  }
  return program;
}

glm::mat4 ToFloat(const glm::dmat4& m) { return glm::mat4(m); }

}  // namespace

void Lighting::Check() const {
  if (!(ambient >= 0 && ambient <= 4)) throw OptionError("ambient", "must be in [0, 4]");
  if (!(intensity >= 0 && intensity <= 4))
    throw OptionError("intensity", "must be in [0, 4]");
  if (!(glm::length(direction_in_cam) > 1e-9) ||
      !std::isfinite(glm::length(direction_in_cam)))
    throw OptionError("direction_in_cam", "must be a non-zero vector");
}

void CheckRenderRequest(const RenderRequest& request) {
  request.camera.Check();
  request.lighting.Check();
  request.shape.Check();
  if (request.outputs == 0 || request.outputs >= (1u << 5))
    throw OptionError("render: no valid output requested");
  for (double v : request.pose.ToVector())
    if (!std::isfinite(v)) throw OptionError("render: the pose has a non-finite value");
  if (const auto& tex = request.appearance.texture;
      tex && (tex->channels != 3 || tex->empty()))
    throw OptionError("render: the texture must be a non-empty RGB image");
}

struct Renderer::Impl {
  const HandRig& rig;
  RendererOptions options;
  GlContext context;
  GLuint full_program = 0, mask_program = 0;
  GLuint vao = 0, dynamic_vbo = 0, static_vbo = 0, ibo = 0;
  GLuint fbo = 0, mask_fbo = 0, depth_buffer = 0;
  GLuint attachments[kNumAttachments] = {};
  GLuint albedo_texture = 0;
  // Held so that its address cannot be reused by another texture while cached.
  std::shared_ptr<const Image8> uploaded_texture;
  int fbo_width = 0, fbo_height = 0;
  std::vector<SkinnedVertex> skinned;
  std::vector<glm::vec4> clip_positions;
  std::vector<float> depth_scratch;

  Impl(const HandRig& r, RendererOptions o) : rig(r), options(o) {
    full_program = LinkProgram(kVertexShader, kFragmentShader);
    mask_program = LinkProgram(kMaskVertexShader, kMaskFragmentShader);
    CreateMeshBuffers();
    glGenFramebuffers(1, &fbo);
    glGenFramebuffers(1, &mask_fbo);
    glGenTextures(1, &albedo_texture);
  }

  ~Impl() {
    try {
      context.MakeCurrent();
    } catch (const ResourceError&) {
      return;  // the context is gone with its objects
    }
    glDeleteProgram(full_program);
    glDeleteProgram(mask_program);
    glDeleteBuffers(1, &dynamic_vbo);
    glDeleteBuffers(1, &static_vbo);
    glDeleteBuffers(1, &ibo);
    glDeleteVertexArrays(1, &vao);
    glDeleteTextures(kNumAttachments, attachments);
    glDeleteTextures(1, &albedo_texture);
    glDeleteRenderbuffers(1, &depth_buffer);
    glDeleteFramebuffers(1, &fbo);
    glDeleteFramebuffers(1, &mask_fbo);
  }

  void CreateMeshBuffers() {
    const size_t n = rig.num_vertices();
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &dynamic_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, dynamic_vbo);
    glBufferData(GL_ARRAY_BUFFER, n * sizeof(SkinnedVertex), nullptr, GL_STREAM_DRAW);
    glVertexAttribPointer(
        0, 3, GL_FLOAT, GL_FALSE, sizeof(SkinnedVertex),
        reinterpret_cast<void*>(offsetof(SkinnedVertex, position_in_world)));
    glVertexAttribPointer(
        1, 3, GL_FLOAT, GL_FALSE, sizeof(SkinnedVertex),
        reinterpret_cast<void*>(offsetof(SkinnedVertex, normal_in_world)));
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);

    // UV (2 floats) and part label (1 float) per vertex never change.
    std::vector<float> statics(n * 3);
    for (size_t v = 0; v < n; ++v) {
      statics[3 * v + 0] = rig.uvs[v].x;
      statics[3 * v + 1] = rig.uvs[v].y;
      statics[3 * v + 2] = float(rig.vertex_parts[v]);
    }
    glGenBuffers(1, &static_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, static_vbo);
    glBufferData(GL_ARRAY_BUFFER, statics.size() * sizeof(float), statics.data(),
                 GL_STATIC_DRAW);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, 3 * sizeof(float),
                          reinterpret_cast<void*>(2 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glEnableVertexAttribArray(3);

    glGenBuffers(1, &ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, rig.indices.size() * sizeof(uint32_t),
                 rig.indices.data(), GL_STATIC_DRAW);
  }

  void EnsureFramebuffer(int width, int height) {
    if (width == fbo_width && height == fbo_height) return;
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glDeleteTextures(kNumAttachments, attachments);
    glGenTextures(kNumAttachments, attachments);
    for (int i = 0; i < kNumAttachments; ++i) {
      glBindTexture(GL_TEXTURE_2D, attachments[i]);
      glTexStorage2D(GL_TEXTURE_2D, 1, kInternalFormats[i], width, height);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + i, GL_TEXTURE_2D,
                             attachments[i], 0);
    }
    glBindTexture(GL_TEXTURE_2D, 0);  // no attachment stays bound for sampling
    glDeleteRenderbuffers(1, &depth_buffer);
    glGenRenderbuffers(1, &depth_buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_buffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              depth_buffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw ResourceError("OpenGL framebuffer of " + std::to_string(width) + "x" +
                          std::to_string(height) + " is incomplete");
    // The silhouette alone draws into a framebuffer with only the mask
    // attached: llvmpipe does measurably less work per draw than with four
    // attachments of which three are disabled.
    glBindFramebuffer(GL_FRAMEBUFFER, mask_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D,
                           attachments[3], 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              depth_buffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw ResourceError("OpenGL mask framebuffer is incomplete");
    fbo_width = width;
    fbo_height = height;
  }

  void UploadTexture(const std::shared_ptr<const Image8>& shared) {
    if (uploaded_texture == shared) return;
    const Image8& texture = *shared;
    glBindTexture(GL_TEXTURE_2D, albedo_texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // Row 0 of the image goes to t = 0, matching the rig's UVs (v = 0 at the top).
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, texture.width, texture.height, 0, GL_RGB,
                 GL_UNSIGNED_BYTE, texture.pixels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    uploaded_texture = shared;
  }

  void SetUniforms(GLuint program, const RenderRequest& request) {
    const Camera& camera = request.camera;
    const glm::mat4 clip_from_world =
        ToFloat(camera.ClipFromCam() * camera.cam_from_world);
    glUniformMatrix4fv(glGetUniformLocation(program, "clip_from_world"), 1, GL_FALSE,
                       &clip_from_world[0][0]);
    if (program != full_program) return;
    const glm::mat3 rotation = glm::mat3(glm::dmat3(camera.cam_from_world));
    glUniformMatrix3fv(glGetUniformLocation(program, "cam_from_world_rotation"), 1,
                       GL_FALSE, &rotation[0][0]);
    const glm::vec3 light = glm::normalize(glm::vec3(request.lighting.direction_in_cam));
    glUniform3fv(glGetUniformLocation(program, "light_in_cam"), 1, &light[0]);
    glUniform1f(glGetUniformLocation(program, "ambient"),
                float(request.lighting.ambient));
    glUniform1f(glGetUniformLocation(program, "intensity"),
                float(request.lighting.intensity));
    const glm::vec3 skin(request.appearance.skin_rgb);
    glUniform3fv(glGetUniformLocation(program, "skin_rgb"), 1, &skin[0]);
    const glm::vec3 gain(request.appearance.albedo_gain);
    glUniform3fv(glGetUniformLocation(program, "albedo_gain"), 1, &gain[0]);
    const bool textured = request.appearance.texture != nullptr;
    glUniform1i(glGetUniformLocation(program, "use_texture"), textured);
    if (textured) {
      glActiveTexture(GL_TEXTURE0);
      UploadTexture(request.appearance.texture);
      glBindTexture(GL_TEXTURE_2D, albedo_texture);
      glUniform1i(glGetUniformLocation(program, "albedo_texture"), 0);
    }
  }

  void Draw(const RenderRequest& request) {
    const unsigned outputs = request.outputs;
    const int width = request.camera.intrinsics.width,
              height = request.camera.intrinsics.height;
    EnsureFramebuffer(width, height);

    const bool shaded = outputs & (kOutputGrey | kOutputColor | kOutputLabels);
    const PosedSkeleton skeleton = PoseSkeleton(rig, request.shape, request.pose);
    SkinMesh(rig, skeleton, &skinned, /*with_normals=*/shaded);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, dynamic_vbo);
    glBufferSubData(GL_ARRAY_BUFFER, 0, skinned.size() * sizeof(SkinnedVertex),
                    skinned.data());

    const GLenum draw_buffers[kNumAttachments] = {
        GLenum(outputs & kOutputColor ? GL_COLOR_ATTACHMENT0 : GL_NONE),
        GLenum(outputs & kOutputGrey ? GL_COLOR_ATTACHMENT1 : GL_NONE),
        GLenum(outputs & kOutputLabels ? GL_COLOR_ATTACHMENT2 : GL_NONE),
        GLenum(outputs & kOutputMask ? GL_COLOR_ATTACHMENT3 : GL_NONE)};
    glBindFramebuffer(GL_FRAMEBUFFER, shaded ? fbo : mask_fbo);
    if (shaded) {
      glDrawBuffers(kNumAttachments, draw_buffers);
    } else {
      const GLenum mask_buffer = GL_COLOR_ATTACHMENT0;
      glDrawBuffers(1, &mask_buffer);
    }
    glViewport(0, 0, width, height);

    const glm::vec3 bg(request.appearance.background_rgb);
    const float clear_color[4] = {bg.r, bg.g, bg.b, 1.0f};
    const float clear_grey[4] = {0.299f * bg.r + 0.587f * bg.g + 0.114f * bg.b, 0, 0, 0};
    const float zero[4] = {0, 0, 0, 0};
    if (outputs & kOutputColor) glClearBufferfv(GL_COLOR, 0, clear_color);
    if (outputs & kOutputGrey) glClearBufferfv(GL_COLOR, 1, clear_grey);
    if (outputs & kOutputLabels) glClearBufferfv(GL_COLOR, 2, zero);
    if (outputs & kOutputMask) glClearBufferfv(GL_COLOR, shaded ? 3 : 0, zero);
    // A silhouette is the union of the triangles: it needs no depth test,
    // which saves llvmpipe the depth buffer's traffic.
    const bool depth_tested = shaded || (outputs & kOutputDepth);
    if (depth_tested) {
      const float far_depth = 1.0f;
      glClearBufferfv(GL_DEPTH, 0, &far_depth);
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LESS);
    } else {
      glDisable(GL_DEPTH_TEST);
    }
    if (options.cull_back_faces) {
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
      // ClipFromCam() flips the image vertically, which mirrors the winding.
      glFrontFace(GL_CW);
    } else {
      glDisable(GL_CULL_FACE);
    }
    const GLuint program = shaded ? full_program : mask_program;
    glUseProgram(program);
    SetUniforms(program, request);
    glDrawElements(GL_TRIANGLES, GLsizei(rig.indices.size()), GL_UNSIGNED_INT, nullptr);
  }

  // A mask-only request on the CPU; false if OpenGL must clip it.
  bool RasterizeOnCpu(const RenderRequest& request, RenderResult* result) {
    const PosedSkeleton skeleton = PoseSkeleton(rig, request.shape, request.pose);
    SkinMesh(rig, skeleton, &skinned, /*with_normals=*/false);
    // In float, as the vertex shader computes it.
    const Camera& camera = request.camera;
    const glm::mat4 clip_from_world =
        ToFloat(camera.ClipFromCam() * camera.cam_from_world);
    clip_positions.resize(skinned.size());
    for (size_t v = 0; v < skinned.size(); ++v)
      clip_positions[v] = clip_from_world * glm::vec4(skinned[v].position_in_world, 1.0f);
    const int width = camera.intrinsics.width, height = camera.intrinsics.height;
    Image8& mask = result->mask;
    if (mask.width != width || mask.height != height || mask.channels != 1 ||
        mask.pixels.size() != size_t(width) * height)
      mask = Image8(width, height, 1);
    else
      std::fill(mask.pixels.begin(), mask.pixels.end(), uint8_t(0));
    if (!RasterizeSilhouette(clip_positions, rig.indices, options.cull_back_faces, &mask))
      return false;
    result->grey = {};
    result->color = {};
    result->labels = {};
    result->depth = {};
    return true;
  }

  void ReadAttachment(GLuint framebuffer, int index, GLenum format, int channels,
                      Image8* image) {
    const int width = fbo_width, height = fbo_height;
    if (image->width != width || image->height != height || image->channels != channels ||
        image->pixels.size() != size_t(width) * height * channels)
      *image = Image8(width, height, channels);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    glReadBuffer(GL_COLOR_ATTACHMENT0 + index);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, format, GL_UNSIGNED_BYTE, image->pixels.data());
  }

  void ReadDepth(const Camera& camera, ImageF* image) {
    const int width = fbo_width, height = fbo_height;
    if (image->width != width || image->height != height || image->channels != 1 ||
        image->pixels.size() != size_t(width) * height)
      *image = ImageF(width, height, 1);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, image->pixels.data());
    const double n = camera.near_m, f = camera.far_m;
    const bool perspective = camera.projection == Projection::kPerspective;
    for (float& d : image->pixels) {
      if (d >= 1.0f) {
        d = std::numeric_limits<float>::infinity();
        continue;
      }
      const double ndc = 2.0 * d - 1.0;
      d = float(perspective ? 2 * f * n / ((f + n) - ndc * (f - n)) : n + d * (f - n));
    }
  }

  void Read(const RenderRequest& request, RenderResult* result) {
    const unsigned outputs = request.outputs;
    // Outputs not asked for are emptied, so a reused result never carries an
    // earlier request's images.
    if (!(outputs & kOutputMask)) result->mask = {};
    if (!(outputs & kOutputColor)) result->color = {};
    if (!(outputs & kOutputGrey)) result->grey = {};
    if (!(outputs & kOutputLabels)) result->labels = {};
    if (!(outputs & kOutputDepth)) result->depth = {};
    const bool shaded = outputs & (kOutputGrey | kOutputColor | kOutputLabels);
    if (outputs & kOutputMask) {
      if (shaded)
        ReadAttachment(fbo, 3, GL_RED, 1, &result->mask);
      else
        ReadAttachment(mask_fbo, 0, GL_RED, 1, &result->mask);
    }
    if (outputs & kOutputColor) ReadAttachment(fbo, 0, GL_RGB, 3, &result->color);
    if (outputs & kOutputGrey) ReadAttachment(fbo, 1, GL_RED, 1, &result->grey);
    if (outputs & kOutputLabels) ReadAttachment(fbo, 2, GL_RED, 1, &result->labels);
    if (outputs & kOutputDepth) ReadDepth(request.camera, &result->depth);
  }
};

Renderer::Renderer(const HandRig& rig, RendererOptions options)
    : impl_(std::make_unique<Impl>(rig, options)) {}

Renderer::~Renderer() = default;

const HandRig& Renderer::rig() const { return impl_->rig; }

RenderResult Renderer::Render(const RenderRequest& request) {
  RenderResult result;
  Render(request, &result);
  return result;
}

void Renderer::Render(const RenderRequest& request, RenderResult* result) {
  CheckRenderRequest(request);
  if (impl_->options.cpu_silhouettes && request.outputs == kOutputMask &&
      impl_->RasterizeOnCpu(request, result))
    return;
  impl_->context.EnsureCurrent();
  impl_->Draw(request);
  impl_->Read(request, result);
}

std::vector<RenderResult> Renderer::RenderBatch(
    const std::vector<RenderRequest>& requests) {
  std::vector<RenderResult> results(requests.size());
  for (size_t i = 0; i < requests.size(); ++i) Render(requests[i], &results[i]);
  return results;
}

}  // namespace sleight
