#include "renderer/rasterizer.h"

#include <GL/glcorearb.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "renderer/asset_cache.h"
#include "renderer/gl_context.h"
#include "scene/color.h"
#include "scene/error.h"

namespace berrysynth::renderer {
namespace {

// Every GL entry point the raster pass uses, loaded from the context by name.
#define BERRYSYNTH_GL_FUNCTIONS(X)                                                              \
    X(PFNGLGETERRORPROC, GetError)                                                              \
    X(PFNGLVIEWPORTPROC, Viewport)                                                              \
    X(PFNGLENABLEPROC, Enable)                                                                  \
    X(PFNGLDISABLEPROC, Disable)                                                                \
    X(PFNGLDEPTHFUNCPROC, DepthFunc)                                                            \
    X(PFNGLREADPIXELSPROC, ReadPixels)                                                          \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                                                        \
    X(PFNGLREADBUFFERPROC, ReadBuffer)                                                          \
    X(PFNGLCREATESHADERPROC, CreateShader)                                                      \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                                                      \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                                                    \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                                                        \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                              \
    X(PFNGLDELETESHADERPROC, DeleteShader)                                                      \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                                    \
    X(PFNGLATTACHSHADERPROC, AttachShader)                                                      \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                                        \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                                      \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                                            \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                                          \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                                    \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                                          \
    X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                                              \
    X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)                                              \
    X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                                          \
    X(PFNGLUNIFORM4FVPROC, Uniform4fv)                                                          \
    X(PFNGLUNIFORM1IPROC, Uniform1i)                                                            \
    X(PFNGLUNIFORM1FPROC, Uniform1f)                                                            \
    X(PFNGLCREATEVERTEXARRAYSPROC, CreateVertexArrays)                                          \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                                          \
    X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                                \
    X(PFNGLCREATEBUFFERSPROC, CreateBuffers)                                                    \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                                    \
    X(PFNGLNAMEDBUFFERSTORAGEPROC, NamedBufferStorage)                                          \
    X(PFNGLVERTEXARRAYVERTEXBUFFERPROC, VertexArrayVertexBuffer)                                \
    X(PFNGLVERTEXARRAYELEMENTBUFFERPROC, VertexArrayElementBuffer)                              \
    X(PFNGLENABLEVERTEXARRAYATTRIBPROC, EnableVertexArrayAttrib)                                \
    X(PFNGLVERTEXARRAYATTRIBFORMATPROC, VertexArrayAttribFormat)                                \
    X(PFNGLVERTEXARRAYATTRIBBINDINGPROC, VertexArrayAttribBinding)                              \
    X(PFNGLDRAWELEMENTSPROC, DrawElements)                                                      \
    X(PFNGLCREATEFRAMEBUFFERSPROC, CreateFramebuffers)                                          \
    X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                                          \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                                                \
    X(PFNGLCREATERENDERBUFFERSPROC, CreateRenderbuffers)                                        \
    X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                                        \
    X(PFNGLNAMEDRENDERBUFFERSTORAGEPROC, NamedRenderbufferStorage)                              \
    X(PFNGLNAMEDFRAMEBUFFERRENDERBUFFERPROC, NamedFramebufferRenderbuffer)                      \
    X(PFNGLNAMEDFRAMEBUFFERDRAWBUFFERSPROC, NamedFramebufferDrawBuffers)                        \
    X(PFNGLNAMEDFRAMEBUFFERREADBUFFERPROC, NamedFramebufferReadBuffer)                          \
    X(PFNGLCHECKNAMEDFRAMEBUFFERSTATUSPROC, CheckNamedFramebufferStatus)                        \
    X(PFNGLCLEARNAMEDFRAMEBUFFERFVPROC, ClearNamedFramebufferfv)

struct Gl {
#define BERRYSYNTH_GL_MEMBER(type, name) type name = nullptr;
    BERRYSYNTH_GL_FUNCTIONS(BERRYSYNTH_GL_MEMBER)
#undef BERRYSYNTH_GL_MEMBER
    explicit Gl(const GlContext& context) {
#define BERRYSYNTH_GL_LOAD(type, name) name = reinterpret_cast<type>(context.ProcAddress("gl" #name));
        BERRYSYNTH_GL_FUNCTIONS(BERRYSYNTH_GL_LOAD)
#undef BERRYSYNTH_GL_LOAD
    }
};

constexpr int kMaxLights = 8;

const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 color;
uniform mat4 camera_from_object;
uniform mat3 normal_camera_from_object;
uniform mat4 clip_from_camera;
out vec3 p_cam;
out vec3 n_cam;
out vec3 albedo;
void main() {
    vec4 p = camera_from_object * vec4(position, 1.0);
    p_cam = p.xyz;
    n_cam = normal_camera_from_object * normal;
    albedo = color;
    gl_Position = clip_from_camera * p;
}
)";

// Blinn-Phong with a roughness-derived exponent and Schlick Fresnel, a hemisphere ambient term;
// lighting in linear RGB, output encoded to sRGB.
const char* kFragmentShader = R"(#version 450 core
in vec3 p_cam;
in vec3 n_cam;
in vec3 albedo;
layout(location = 0) out vec4 out_color;
layout(location = 1) out float out_depth;
const int kMaxLights = 8;
uniform int light_count;
uniform vec4 light_vector[kMaxLights];  // xyz: direction the light travels (w = 0) or position (w = 1)
uniform vec3 light_radiance[kMaxLights];
uniform vec3 ambient_sky;
uniform vec3 ambient_ground;
uniform vec3 up_cam;
uniform float roughness;
uniform float specular;
vec3 ToSrgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
void main() {
    vec3 v = normalize(-p_cam);
    vec3 n = normalize(n_cam);
    if (dot(n, v) < 0.0) n = -n;  // thin surfaces (sepals, leaves) are lit from either side
    float hemi = 0.5 + 0.5 * dot(n, up_cam);
    vec3 c = albedo * mix(ambient_ground, ambient_sky, hemi);
    float shininess = 2.0 / max(roughness * roughness, 1e-3) - 2.0;
    for (int i = 0; i < light_count; ++i) {
        vec3 l;
        vec3 e = light_radiance[i];
        if (light_vector[i].w == 0.0) {
            l = -light_vector[i].xyz;
        } else {
            vec3 d = light_vector[i].xyz - p_cam;
            float r2 = max(dot(d, d), 1e-6);
            l = d / sqrt(r2);
            e /= r2;
        }
        float ndl = max(dot(n, l), 0.0);
        if (ndl <= 0.0) continue;
        vec3 h = normalize(l + v);
        float fresnel = specular + (1.0 - specular) * pow(1.0 - max(dot(h, v), 0.0), 5.0);
        float spec = fresnel * (shininess + 8.0) / 8.0 * pow(max(dot(n, h), 0.0), shininess);
        c += e * ndl * (albedo * (1.0 - specular) + vec3(spec));
    }
    out_color = vec4(ToSrgb(c), 1.0);
    out_depth = p_cam.z;
}
)";

struct GpuMesh {
    GLuint vao = 0;
    GLuint buffers[4] = {};
    GLsizei index_count = 0;
    scene::Material material;
};

constexpr float kNearM = 0.005f;
constexpr float kFarM = 200.0f;

}  // namespace

struct Rasterizer::Impl {
    GlContext& context;
    Gl gl;
    GLuint program = 0;
    GLuint fbo = 0;
    GLuint renderbuffers[3] = {};  // colour, z, depth-stencil
    int width = 0, height = 0;
    AssetCache<GpuMesh> meshes;  // by asset id
    cv::Mat rgba;

    explicit Impl(GlContext& c)
        : context(c), gl(c), meshes([this](GpuMesh& m) {
              gl.DeleteBuffers(4, m.buffers);
              gl.DeleteVertexArrays(1, &m.vao);
          }) {}

    void CheckGl(const char* what) {
        const GLenum e = gl.GetError();
        if (e != GL_NO_ERROR) ThrowIo(std::string("OpenGL error ") + std::to_string(e) + " in " + what);
    }

    GLuint Compile(GLenum type, const char* source) {
        const GLuint s = gl.CreateShader(type);
        gl.ShaderSource(s, 1, &source, nullptr);
        gl.CompileShader(s);
        GLint ok = 0;
        gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            char log[4096];
            gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
            ThrowIo(std::string("shader compilation failed: ") + log);
        }
        return s;
    }

    void BuildProgram() {
        const GLuint vs = Compile(GL_VERTEX_SHADER, kVertexShader);
        const GLuint fs = Compile(GL_FRAGMENT_SHADER, kFragmentShader);
        program = gl.CreateProgram();
        gl.AttachShader(program, vs);
        gl.AttachShader(program, fs);
        gl.LinkProgram(program);
        gl.DeleteShader(vs);
        gl.DeleteShader(fs);
        GLint ok = 0;
        gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
        if (!ok) {
            char log[4096];
            gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
            ThrowIo(std::string("shader link failed: ") + log);
        }
    }

    void Resize(int w, int h) {
        if (w == width && h == height) return;
        if (fbo) {
            gl.DeleteFramebuffers(1, &fbo);
            gl.DeleteRenderbuffers(3, renderbuffers);
        }
        gl.CreateFramebuffers(1, &fbo);
        gl.CreateRenderbuffers(3, renderbuffers);
        gl.NamedRenderbufferStorage(renderbuffers[0], GL_RGBA8, w, h);
        gl.NamedRenderbufferStorage(renderbuffers[1], GL_R32F, w, h);
        gl.NamedRenderbufferStorage(renderbuffers[2], GL_DEPTH_COMPONENT32F, w, h);
        gl.NamedFramebufferRenderbuffer(fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, renderbuffers[0]);
        gl.NamedFramebufferRenderbuffer(fbo, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, renderbuffers[1]);
        gl.NamedFramebufferRenderbuffer(fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, renderbuffers[2]);
        const GLenum draw[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
        gl.NamedFramebufferDrawBuffers(fbo, 2, draw);
        if (gl.CheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            ThrowIo("OpenGL framebuffer of " + std::to_string(w) + "x" + std::to_string(h) + " is incomplete");
        }
        width = w;
        height = h;
        CheckGl("framebuffer setup");
    }

    const GpuMesh& Upload(const scene::Asset& asset) { return meshes.Get(asset.id, [&] { return MakeGpuMesh(asset.mesh); }); }

    GpuMesh MakeGpuMesh(const scene::Mesh& m) {
        GpuMesh g;
        g.material = m.material;
        g.index_count = static_cast<GLsizei>(3 * m.triangles.size());
        gl.CreateVertexArrays(1, &g.vao);
        gl.CreateBuffers(4, g.buffers);
        const std::vector<Eigen::Vector3f>* attributes[3] = {&m.positions, &m.normals, &m.colors};
        for (GLuint a = 0; a < 3; ++a) {
            BERRYSYNTH_CHECK(attributes[a]->size() == m.positions.size());
            gl.NamedBufferStorage(g.buffers[a], attributes[a]->size() * sizeof(Eigen::Vector3f), attributes[a]->data(), 0);
            gl.VertexArrayVertexBuffer(g.vao, a, g.buffers[a], 0, sizeof(Eigen::Vector3f));
            gl.EnableVertexArrayAttrib(g.vao, a);
            gl.VertexArrayAttribFormat(g.vao, a, 3, GL_FLOAT, GL_FALSE, 0);
            gl.VertexArrayAttribBinding(g.vao, a, a);
        }
        gl.NamedBufferStorage(g.buffers[3], m.triangles.size() * sizeof(Eigen::Vector3i), m.triangles.data(), 0);
        gl.VertexArrayElementBuffer(g.vao, g.buffers[3]);
        CheckGl("mesh upload");
        return g;
    }
};

Rasterizer::Rasterizer(GlContext& context) : impl_(std::make_unique<Impl>(context)) {
    impl_->BuildProgram();
}

Rasterizer::~Rasterizer() {
    Gl& gl = impl_->gl;
    if (impl_->fbo) {
        gl.DeleteFramebuffers(1, &impl_->fbo);
        gl.DeleteRenderbuffers(3, impl_->renderbuffers);
    }
    gl.DeleteProgram(impl_->program);
}

void Rasterizer::Draw(const scene::FrameDescription& frame, cv::Mat& color_bgr, cv::Mat& depth_m) {
    Impl& r = *impl_;
    Gl& gl = r.gl;
    const scene::CameraIntrinsics& k = frame.camera;
    r.context.MakeCurrent();
    r.Resize(k.width, k.height);
    gl.BindFramebuffer(GL_FRAMEBUFFER, r.fbo);
    gl.Viewport(0, 0, k.width, k.height);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.Disable(GL_CULL_FACE);

    // Pinhole projection of the OpenCV camera with the pixel centre (u, v) at window
    // coordinates (u + 0.5, v + 0.5): rows come back top row first, so no flip is needed.
    const float w = static_cast<float>(k.width), h = static_cast<float>(k.height);
    Eigen::Matrix4f clip_from_camera = Eigen::Matrix4f::Zero();
    clip_from_camera(0, 0) = static_cast<float>(2 * k.fx / w);
    clip_from_camera(0, 2) = static_cast<float>(2 * (k.cx + 0.5) / w - 1);
    clip_from_camera(1, 1) = static_cast<float>(2 * k.fy / h);
    clip_from_camera(1, 2) = static_cast<float>(2 * (k.cy + 0.5) / h - 1);
    clip_from_camera(2, 2) = (kFarM + kNearM) / (kFarM - kNearM);
    clip_from_camera(2, 3) = -2 * kFarM * kNearM / (kFarM - kNearM);
    clip_from_camera(3, 2) = 1;

    const float zero[4] = {0, 0, 0, 0};
    const float far_depth = 1.0f;
    gl.ClearNamedFramebufferfv(r.fbo, GL_COLOR, 0, zero);
    gl.ClearNamedFramebufferfv(r.fbo, GL_COLOR, 1, zero);
    gl.ClearNamedFramebufferfv(r.fbo, GL_DEPTH, 0, &far_depth);

    gl.UseProgram(r.program);
    auto loc = [&](const char* name) { return gl.GetUniformLocation(r.program, name); };
    gl.UniformMatrix4fv(loc("clip_from_camera"), 1, GL_FALSE, clip_from_camera.data());
    const Eigen::Isometry3d camera_from_world = frame.world_from_camera.inverse();
    const Eigen::Vector3f up_cam = (camera_from_world.linear() * Eigen::Vector3d::UnitZ()).cast<float>();
    gl.Uniform3fv(loc("up_cam"), 1, up_cam.data());
    gl.Uniform3fv(loc("ambient_sky"), 1, frame.ambient_sky.data());
    gl.Uniform3fv(loc("ambient_ground"), 1, frame.ambient_ground.data());
    const int light_count = std::min<int>(kMaxLights, static_cast<int>(frame.lights.size()));
    gl.Uniform1i(loc("light_count"), light_count);
    for (int i = 0; i < light_count; ++i) {
        const scene::Light& l = frame.lights[i];
        Eigen::Vector4f v;
        if (l.directional) {
            v << (camera_from_world.linear() * l.direction_world).cast<float>(), 0.0f;
        } else {
            v << (camera_from_world * l.position_world).cast<float>(), 1.0f;
        }
        const std::string index = "[" + std::to_string(i) + "]";
        gl.Uniform4fv(loc(("light_vector" + index).c_str()), 1, v.data());
        gl.Uniform3fv(loc(("light_radiance" + index).c_str()), 1, l.radiance.data());
    }
    const GLint camera_from_object_loc = loc("camera_from_object");
    const GLint normal_loc = loc("normal_camera_from_object");
    const GLint roughness_loc = loc("roughness");
    const GLint specular_loc = loc("specular");
    // Nearest first, so that the depth test rejects hidden fragments before they are shaded.
    std::vector<const scene::Instance*> order;
    for (const scene::Instance& inst : frame.instances) order.push_back(&inst);
    const auto depth = [&](const scene::Instance* inst) { return (camera_from_world * inst->world_from_object.translation()).z(); };
    std::sort(order.begin(), order.end(), [&](const auto* a, const auto* b) { return depth(a) < depth(b); });
    for (const scene::Instance* instance : order) {
        const scene::Instance& inst = *instance;
        const GpuMesh& m = r.Upload(*inst.asset);
        const Eigen::Isometry3d camera_from_object = camera_from_world * inst.world_from_object;
        const Eigen::Matrix4f mv = camera_from_object.matrix().cast<float>();
        const Eigen::Matrix3f nm = camera_from_object.linear().inverse().transpose().cast<float>();
        gl.UniformMatrix4fv(camera_from_object_loc, 1, GL_FALSE, mv.data());
        gl.UniformMatrix3fv(normal_loc, 1, GL_FALSE, nm.data());
        gl.Uniform1f(roughness_loc, m.material.roughness);
        gl.Uniform1f(specular_loc, m.material.specular);
        gl.BindVertexArray(m.vao);
        gl.DrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
    }
    r.CheckGl("draw");
    r.meshes.EndFrame();

    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    r.rgba.create(k.height, k.width, CV_8UC4);
    gl.NamedFramebufferReadBuffer(r.fbo, GL_COLOR_ATTACHMENT0);
    gl.ReadPixels(0, 0, k.width, k.height, GL_RGBA, GL_UNSIGNED_BYTE, r.rgba.data);
    depth_m.create(k.height, k.width, CV_32F);
    gl.NamedFramebufferReadBuffer(r.fbo, GL_COLOR_ATTACHMENT1);
    gl.ReadPixels(0, 0, k.width, k.height, GL_RED, GL_FLOAT, depth_m.data);
    r.CheckGl("read back");
    color_bgr.create(k.height, k.width, CV_8UC3);
    // Background pixels (depth 0) get the sky colour; the rest swap RGBA to BGR.
    const auto to_srgb8 = [](float c) { return static_cast<uint8_t>(std::lround(scene::LinearToSrgb(c) * 255)); };
    const Eigen::Vector3f& bg = frame.background;
    const cv::Vec3b sky(to_srgb8(bg.z()), to_srgb8(bg.y()), to_srgb8(bg.x()));
    for (int y = 0; y < k.height; ++y) {
        const cv::Vec4b* in = r.rgba.ptr<cv::Vec4b>(y);
        const float* d = depth_m.ptr<float>(y);
        cv::Vec3b* out = color_bgr.ptr<cv::Vec3b>(y);
        for (int x = 0; x < k.width; ++x) {
            out[x] = d[x] > 0 ? cv::Vec3b(in[x][2], in[x][1], in[x][0]) : sky;
        }
    }
}

}  // namespace berrysynth::renderer
