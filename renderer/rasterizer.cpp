#include "renderer/rasterizer.h"

#include <GL/glcorearb.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "renderer/asset_cache.h"
#include "renderer/backdrop.h"
#include "renderer/color_sensor.h"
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
    X(PFNGLDRAWARRAYSPROC, DrawArrays)                                                          \
    X(PFNGLTEXTURESTORAGE2DPROC, TextureStorage2D)                                              \
    X(PFNGLTEXTURESUBIMAGE2DPROC, TextureSubImage2D)                                            \
    X(PFNGLTEXTURESUBIMAGE3DPROC, TextureSubImage3D)                                            \
    X(PFNGLFLUSHPROC, Flush)                                                                    \
    X(PFNGLGENERATETEXTUREMIPMAPPROC, GenerateTextureMipmap)                                    \
    X(PFNGLNAMEDFRAMEBUFFERTEXTUREPROC, NamedFramebufferTexture)                                \
    X(PFNGLCREATEFRAMEBUFFERSPROC, CreateFramebuffers)                                          \
    X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                                          \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                                                \
    X(PFNGLCREATERENDERBUFFERSPROC, CreateRenderbuffers)                                        \
    X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                                        \
    X(PFNGLNAMEDRENDERBUFFERSTORAGEPROC, NamedRenderbufferStorage)                              \
    X(PFNGLNAMEDFRAMEBUFFERRENDERBUFFERPROC, NamedFramebufferRenderbuffer)                      \
    X(PFNGLCLEARNAMEDFRAMEBUFFERUIVPROC, ClearNamedFramebufferuiv)                              \
    X(PFNGLNAMEDFRAMEBUFFERREADBUFFERPROC, NamedFramebufferReadBuffer)                          \
    X(PFNGLCHECKNAMEDFRAMEBUFFERSTATUSPROC, CheckNamedFramebufferStatus)                        \
    X(PFNGLCLEARNAMEDFRAMEBUFFERFVPROC, ClearNamedFramebufferfv)                                \
    X(PFNGLNAMEDFRAMEBUFFERDRAWBUFFERPROC, NamedFramebufferDrawBuffer)                          \
    X(PFNGLCREATETEXTURESPROC, CreateTextures)                                                  \
    X(PFNGLDELETETEXTURESPROC, DeleteTextures)                                                  \
    X(PFNGLTEXTURESTORAGE3DPROC, TextureStorage3D)                                              \
    X(PFNGLTEXTUREPARAMETERIPROC, TextureParameteri)                                            \
    X(PFNGLBINDTEXTUREUNITPROC, BindTextureUnit)                                                \
    X(PFNGLSCISSORPROC, Scissor)                                                                \
    X(PFNGLFRONTFACEPROC, FrontFace)                                                            \
    X(PFNGLUNIFORM1IVPROC, Uniform1iv)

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

using scene::kMaxLights;
static_assert(kMaxLights == 8, "the lighting shader's kMaxLights");

// The geometry program comes in variants (Variant): as written, for meshes without a texture;
// with BERRYSYNTH_TEXTURE, whose texture (scene::Mesh::texture) multiplies the colour per pixel,
// filtered through its mipmaps; with BERRYSYNTH_HOLES too, for a texture with holes
// (scene::Texture::HasHoles), whose fragments are discarded on them; and each textured one with
// BERRYSYNTH_NORMAL_MAP, whose normal map (scene::Mesh::normal_map) tilts the shading normal.
// Only the holes' may discard: a shader that may discard loses llvmpipe's early depth test.
enum Variant { kPlain, kTextured, kTexturedNormalMap, kHoles, kHolesNormalMap, kVariants };
const char* const kVariantDefines[kVariants] = {
    "", "#define BERRYSYNTH_TEXTURE\n", "#define BERRYSYNTH_TEXTURE\n#define BERRYSYNTH_NORMAL_MAP\n",
    "#define BERRYSYNTH_TEXTURE\n#define BERRYSYNTH_HOLES\n", "#define BERRYSYNTH_TEXTURE\n#define BERRYSYNTH_HOLES\n#define BERRYSYNTH_NORMAL_MAP\n"};
constexpr GLuint kAlbedoUnit = 4;  // the texture unit of a mesh's texture
constexpr GLuint kNormalMapUnit = 5;

// scene::Texture::Texel and Covers in GLSL, as the ray cast's alpha filter applies them: the
// nearest texel, repeating, v = 0 the bottom row (a texture's rows are uploaded top row first,
// as row 0); alpha < 0.5 here is alpha < 128 there. The map is SRGB8_ALPHA8: fetches give
// linear colour.
#define BERRYSYNTH_TEXEL_GLSL                                                                   \
    "#ifdef BERRYSYNTH_TEXTURE\n"                                                               \
    "in vec2 uv;\n"                                                                             \
    "uniform sampler2D albedo_map;\n"                                                           \
    "vec4 Texel() {\n"                                                                          \
    "    ivec2 size = textureSize(albedo_map, 0);\n"                                            \
    "    vec2 t = vec2(uv.x, 1.0 - uv.y);\n"                                                    \
    "    ivec2 i = clamp(ivec2(floor((t - floor(t)) * vec2(size))), ivec2(0), size - 1);\n"     \
    "    return texelFetch(albedo_map, i, 0);\n"                                                \
    "}\n"                                                                                       \
    "#endif\n"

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
#ifdef BERRYSYNTH_TEXTURE
layout(location = 3) in vec2 uv_in;
out vec2 uv;
#endif
#ifdef BERRYSYNTH_NORMAL_MAP
layout(location = 5) in vec4 tangent_in;  // scene::ComputeTangents
out vec4 t_cam;
#endif
void main() {
    vec4 p = camera_from_object * vec4(position, 1.0);
    p_cam = p.xyz;
    n_cam = normal_camera_from_object * normal;
    albedo = color;
#ifdef BERRYSYNTH_TEXTURE
    uv = uv_in;
#endif
#ifdef BERRYSYNTH_NORMAL_MAP
    t_cam = vec4(mat3(camera_from_object) * tangent_in.xyz, tangent_in.w);
#endif
    gl_Position = clip_from_camera * p;
}
)";

// Deferred shading: llvmpipe shades a triangle's whole 4x4 pixel block however little of it the
// triangle covers, and the berries' triangles are far smaller than a pixel at the usual
// distances, so the geometry pass writes only what the lighting needs and one full-screen pass
// shades each pixel once (foliage bench: 9.5 -> 11.0 frames/s, 189 -> 175 CPU ms per frame; the
// colours agree with forward shading to 1 of 255).
const char* kGeometryFragmentShader = R"(#version 450 core
in vec3 p_cam;
in vec3 n_cam;
in vec3 albedo;
// One integer target (llvmpipe converts and stores each float target separately, and that took
// more of the foliage frame than the packing): x the z-depth's bits (0: nothing drawn), y and z
// the linear RGB albedo and the specular reflectance at normal incidence as half floats, w the
// unit normal facing the camera (octahedral, 12 bits a coordinate) and the roughness (8 bits).
layout(location = 0) out uvec4 out_gbuffer;
uniform float roughness;
uniform float specular;
// The instance's material over its mesh's colours (scene::MaterialOverride).
uniform bool has_color;
uniform vec3 override_color;
uniform vec3 tint;
#ifdef BERRYSYNTH_NORMAL_MAP
in vec4 t_cam;
uniform sampler2D normal_map;  // RGBA8, mipmapped: tangent-space normals in [0, 1]
#endif
)" BERRYSYNTH_TEXEL_GLSL R"(
void main() {
    vec3 base = (has_color ? override_color : albedo) * tint;
#ifdef BERRYSYNTH_HOLES
    vec4 t = Texel();
    if (t.a < 0.5) discard;
    base *= t.rgb;
#elif defined(BERRYSYNTH_TEXTURE)
    // An opaque texture is filtered through its mipmaps, or its fine texels would alias into
    // noise where they are smaller than a pixel (the ground towards the horizon, a 2k texture on
    // a distant berry).
    base *= texture(albedo_map, vec2(uv.x, 1.0 - uv.y)).rgb;
#endif
    vec3 n = normalize(n_cam);
    // Thin surfaces (sepals, leaves) are lit from either side: seen from behind, the normal turns
    // round (a normal map's tilt with it: the same surface, facing the other way).
    float side = dot(n, p_cam) > 0.0 ? -1.0 : 1.0;
#ifdef BERRYSYNTH_NORMAL_MAP
    // The tangent frame, made orthonormal again after interpolation; the map's (0, 0, 1) is n.
    vec3 along_u = normalize(t_cam.xyz - n * dot(n, t_cam.xyz));
    vec3 m = texture(normal_map, vec2(uv.x, 1.0 - uv.y)).xyz * 2.0 - 1.0;
    n = normalize(m.x * along_u + m.y * t_cam.w * cross(n, along_u) + m.z * n);
#endif
    n *= side;
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    vec2 o = n.z >= 0.0 ? n.xy : (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    uvec2 q = uvec2(round((o * 0.5 + 0.5) * 4095.0));
    out_gbuffer = uvec4(floatBitsToUint(p_cam.z), packHalf2x16(base.rg), packHalf2x16(vec2(base.b, specular)),
                        q.x | (q.y << 12) | (uint(round(clamp(roughness, 0.0, 1.0) * 255.0)) << 24));
}
)";

// One triangle over the whole viewport.
const char* kLightingVertexShader = R"(#version 450 core
void main() { gl_Position = vec4(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0, 0.0, 1.0); }
)";

// GGX microfacet specular (Smith-Schlick visibility, Schlick Fresnel) over a Lambert base, so
// that the material's roughness sets how tight and bright a berry's highlight is; a hemisphere
// ambient term, occluded where the ray cast's ambient occlusion says; lights shadowed where its
// shadow rays say (RayCaster::Begin); translucent surfaces, where the ray cast's translucency
// mask says, as Translucent() below. Lighting in linear RGB times the sensor's gain, output
// encoded to sRGB. Pixels where nothing was drawn (z = 0) are left to the CPU (sky, backdrop).
const char* kLightingFragmentShader = R"(#version 450 core
layout(location = 0) out vec4 out_color;
const int kMaxLights = 8;
const float kPi = 3.14159265;
uniform usampler2D gbuffer;  // as the geometry pass packs it
uniform vec4 intrinsics;  // fx, fy, cx, cy
uniform int occlusion_layer;  // lit_masks' layer of the ambient occlusion; -1: none
uniform int translucency_layer;  // lit_masks' layer of the surfaces' translucency; -1: none
uniform int light_count;
uniform vec4 light_vector[kMaxLights];  // xyz: direction the light travels (w = 0) or position (w = 1)
uniform vec3 light_radiance[kMaxLights];
uniform int lit_layer[kMaxLights];  // the light's layer of lit_masks; -1: it casts no shadow
uniform sampler2DArray lit_masks;   // 1 where the light reaches the pixel's surface, 0 in shadow
uniform vec3 ambient_sky;
uniform vec3 ambient_ground;
uniform vec3 up_cam;
uniform vec3 gain_rgb;
// ambient.environment (scene/environment.h), in the variant with BERRYSYNTH_ENVIRONMENT: the
// panorama where nothing was drawn and its ambient light on surfaces, in place of the
// hemisphere's.
#ifdef BERRYSYNTH_ENVIRONMENT
uniform sampler2D environment_map;  // SRGB8, mipmapped: fetches give linear colour
uniform float environment_lod;      // the mip level whose texels match the pixels at the centre
uniform mat3 environment_from_camera;  // the panorama's frame: world, its rotation about +Z undone
uniform float environment_intensity;
uniform vec3 environment_sh[9];  // scene::Panorama::ambient_sh times both intensities
// scene::PanoramaPosition and scene::AmbientLight in GLSL.
vec3 EnvironmentRadiance(vec3 d_cam) {
    vec3 d = normalize(environment_from_camera * d_cam);
    vec2 uv = vec2(0.5 - atan(d.y, d.x) / (2.0 * kPi), acos(clamp(d.z, -1.0, 1.0)) / kPi);
    return environment_intensity * textureLod(environment_map, uv, environment_lod).rgb;
}
vec3 EnvironmentAmbient(vec3 n_cam) {
    vec3 n = environment_from_camera * n_cam;
    float b[9] = float[9](0.282095, 0.488603 * n.y, 0.488603 * n.z, 0.488603 * n.x, 1.092548 * n.x * n.y,
                          1.092548 * n.y * n.z, 0.315392 * (3.0 * n.z * n.z - 1.0), 1.092548 * n.x * n.z,
                          0.546274 * (n.x * n.x - n.y * n.y));
    vec3 e = vec3(0.0);
    for (int k = 0; k < 9; ++k) e += environment_sh[k] * b[k];
    return max(e, vec3(0.0));
}
#endif
vec3 ToSrgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
// The pixel's output: sRGB for the 8-bit target, or, in the variant with BERRYSYNTH_LINEAR, the
// linear light unclipped into the float target, for the colour sensor (ApplyColorSensor).
vec4 Output(vec3 c) {
#ifdef BERRYSYNTH_LINEAR
    return vec4(c, 1.0);
#else
    return vec4(ToSrgb(c), 1.0);
#endif
}
// The camera ray through `at`, in pixel coordinates (pixel (u, v)'s centre is at (u, v); it is
// drawn at window coordinates (u + 0.5, v + 0.5)).
vec3 Ray(vec2 at) { return vec3((at - intrinsics.zw) / intrinsics.xy, 1.0); }
// GGX specular for light from l (n.l = ndl > 0), times pi: radiance is scaled so that a white
// Lambert surface facing the light shows the light's irradiance.
float Specular(vec3 n, vec3 v, vec3 l, float ndl, float specular, float a2, float k, float ndv) {
    vec3 h = normalize(l + v);
    float ndh = max(dot(n, h), 0.0);
    float dd = ndh * ndh * (a2 - 1.0) + 1.0;
    float ggx = a2 / (kPi * dd * dd);
    float vis = 1.0 / ((ndl * (1.0 - k) + k) * (ndv * (1.0 - k) + k) * 4.0);
    // Clamped both ways: dot(h, v) can round to just above 1, and pow of a negative base is
    // undefined in GLSL (NaN on Mesa: black specks, or a crash in the colour sensor).
    float fresnel = specular + (1.0 - specular) * pow(clamp(1.0 - dot(h, v), 0.0, 1.0), 5.0);
    return kPi * ggx * vis * fresnel;
}
// A translucent surface's light from one light (the opaque one's below, but for the terminator
// and the transmitted term): translucency t above 0, e the light's irradiance normal to it from
// l, `through` its mask (RayCaster::Begin: the transmittance through the surface's own flesh
// times 0 where something else shadows it; -1 for a light without shadows). Light that enters
// the flesh comes out around the terminator and where the flesh is thin:
// - n.l is replaced within w = 0.35 t of 0 by (n.l + w)^2 / 4w, which meets it with its slope at
//   w and fades to 0 at -w: a softened terminator, the lit side as the opaque surface's;
// - the light through the flesh, tinted by the albedo (the flesh absorbs what the skin does),
//   leaves towards the camera in a lobe about the light's direction (Barre-Brisebois and
//   Bouchard 2011, "Approximating translucency for a fast, cheap and convincing subsurface
//   scattering look", GDC: its view-dependent term, the normal distortion 0.3, power 3, scale
//   2 t, chosen on docs/pictures/translucency.png), so that a berry lit from behind glows
//   where its flesh is thin, at its outline; a light without shadows has no transmittance
//   and gives no such term.
const float kWrap = 0.35;
const float kTransmitted = 2.0;
vec3 Translucent(vec3 n, vec3 v, vec3 l, vec3 e, float through, float t, vec3 albedo, float specular, float a2, float k,
                 float ndv) {
    float lit = through < 0.0 ? 1.0 : through;
    if (lit <= 0.0) return vec3(0.0);
    float ndl = dot(n, l);
    float w = kWrap * t;
    float diffuse = ndl >= w ? ndl : ndl > -w ? (ndl + w) * (ndl + w) / (4.0 * w) : 0.0;
    vec3 f = albedo * (1.0 - specular) * diffuse;
    if (ndl > 0.0) f += vec3(Specular(n, v, l, ndl, specular, a2, k, ndv) * ndl);
    if (through >= 0.0) f += kTransmitted * t * albedo * pow(max(dot(v, -normalize(l + 0.3 * n)), 0.0), 3.0);
    return lit * e * f;
}
// The light, times the sensor's gain, that leaves the surface packed in g (z > 0) towards the
// camera through pixel px's centre, lit and occluded as its masks say.
vec3 Shade(uvec4 g, ivec2 px) {
    vec3 p_cam = uintBitsToFloat(g.x) * Ray(vec2(px));
    vec2 bs = unpackHalf2x16(g.z);
    vec3 albedo = vec3(unpackHalf2x16(g.y), bs.x);
    float specular = bs.y;
    vec2 o = vec2(uvec2(g.w, g.w >> 12) & 4095u) / 4095.0 * 2.0 - 1.0;
    vec3 n = vec3(o, 1.0 - abs(o.x) - abs(o.y));
    float fold = max(-n.z, 0.0);
    n.xy += vec2(n.x >= 0.0 ? -fold : fold, n.y >= 0.0 ? -fold : fold);
    n = normalize(n);
    float roughness = float(g.w >> 24) / 255.0;
    vec3 v = normalize(-p_cam);
#ifdef BERRYSYNTH_ENVIRONMENT
    vec3 c = albedo * EnvironmentAmbient(n);
#else
    float hemi = 0.5 + 0.5 * dot(n, up_cam);
    vec3 c = albedo * mix(ambient_ground, ambient_sky, hemi);
#endif
    if (occlusion_layer >= 0) c *= texelFetch(lit_masks, ivec3(px, occlusion_layer), 0).r;
    float translucency = translucency_layer < 0 ? 0.0 : texelFetch(lit_masks, ivec3(px, translucency_layer), 0).r;
    float a = max(roughness * roughness, 1e-3);
    float a2 = a * a;
    float k = (roughness + 1.0) * (roughness + 1.0) / 8.0;  // Karis' k for analytic lights
    float ndv = max(dot(n, v), 1e-4);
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
        if (translucency > 0.0) {
            c += Translucent(n, v, l, e, lit_layer[i] < 0 ? -1.0 : texelFetch(lit_masks, ivec3(px, lit_layer[i]), 0).r,
                             translucency, albedo, specular, a2, k, ndv);
            continue;
        }
        float ndl = max(dot(n, l), 0.0);
        if (ndl <= 0.0) continue;
        float lit = lit_layer[i] < 0 ? 1.0 : texelFetch(lit_masks, ivec3(px, lit_layer[i]), 0).r;
        if (lit <= 0.0) continue;
        c += lit * e * ndl * (albedo * (1.0 - specular) + vec3(Specular(n, v, l, ndl, specular, a2, k, ndv)));
    }
    return c * gain_rgb;
}
void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    uvec4 g = texelFetch(gbuffer, px, 0);
    if (uintBitsToFloat(g.x) <= 0.0) {
#ifdef BERRYSYNTH_ENVIRONMENT
        out_color = Output(EnvironmentRadiance(Ray(vec2(px))) * gain_rgb);
#else
        out_color = vec4(0.0);
#endif
        return;
    }
    out_color = Output(Shade(g, px));
}
)";

struct GpuMesh {
    GLuint vao = 0;
    GLuint buffers[6] = {};  // positions, normals, colours, uvs (textured meshes), triangles, tangents (normal maps)
    GLuint texture = 0;      // scene::Mesh::texture, or 0
    GLuint normal_map = 0;   // scene::Mesh::normal_map, or 0
    Variant variant = kPlain;  // kHoles...: the texture has holes (scene::Texture::HasHoles) and is not mipmapped
    GLsizei index_count = 0;
    scene::Material material;
    scene::Bounds bounds;  // model coordinates: the lighting pass's rectangle
    // Back faces culled (scene::IsClosedOutward): procedural berries are closed shells, and
    // their triangles were most of the foliage bench frame's.
    bool cull_back_faces = false;
};

constexpr float kNearM = 0.005f;
constexpr float kFarM = 200.0f;

// The read-back RGBA (of T: uint8_t or float; alpha 0 where nothing was drawn, the environment
// counting as drawn) to BGR, the backdrop picture through `table` (per BGR channel and 8-bit
// value) or `sky` where alpha is 0.
template <typename T>
void ComposeBackground(const cv::Mat& rgba, const cv::Mat* picture, const std::array<std::array<T, 256>, 3>& table,
                       const cv::Vec<T, 3>& sky, cv::Mat& color_bgr) {
    for (int y = 0; y < rgba.rows; ++y) {
        const cv::Vec<T, 4>* in = rgba.ptr<cv::Vec<T, 4>>(y);
        const cv::Vec3b* back = picture ? picture->ptr<cv::Vec3b>(y) : nullptr;
        cv::Vec<T, 3>* out = color_bgr.ptr<cv::Vec<T, 3>>(y);
        for (int x = 0; x < rgba.cols; ++x) {
            if (in[x][3] > 0) out[x] = cv::Vec<T, 3>(in[x][2], in[x][1], in[x][0]);
            else out[x] = back ? cv::Vec<T, 3>(table[0][back[x][0]], table[1][back[x][1]], table[2][back[x][2]]) : sky;
        }
    }
}

}  // namespace

struct Rasterizer::Impl {
    GlContext& context;
    Gl gl;
    GLuint geometry_program[kVariants] = {};
    // [environment][linear]: plain and BERRYSYNTH_ENVIRONMENT, so that frames without a panorama
    // do not carry its lookups behind a uniform branch (whether llvmpipe skips such a branch was
    // not measured); each writing sRGB or, with BERRYSYNTH_LINEAR, linear light. Linked when a
    // frame first needs them (LightingProgram).
    GLuint lighting_program[2][2] = {};
    GLuint empty_vao = 0;  // the lighting pass's triangle has no vertex data
    // The geometry pass draws into the G-buffer texture (kGeometryFragmentShader) and a depth
    // buffer; the lighting pass reads it and draws the colour.
    GLuint geometry_fbo = 0;
    GLuint lighting_fbo = 0;
    GLuint linear_fbo = 0;  // the lighting pass's float target, where the colour sensor acts on the light
    GLuint gbuffer = 0;
    GLuint renderbuffers[3] = {};  // depth, colour (sRGB, 8-bit), colour (linear, float)
    GLuint lit_masks = 0;  // GL_TEXTURE_2D_ARRAY, R8, a layer per shadowed light and the occlusion
    int lit_layers = 0;
    int width = 0, height = 0;  // the frame's pixels
    AssetCache<GpuMesh> meshes;  // by asset id
    // The last environment panorama uploaded: a run shows one.
    std::shared_ptr<const scene::Panorama> environment_panorama;
    GLuint environment_texture = 0;
    Backdrop backdrop;
    cv::Mat rgba, rgba_linear;

    explicit Impl(GlContext& c)
        : context(c), gl(c), meshes([this](GpuMesh& m) {
              gl.DeleteBuffers(6, m.buffers);
              gl.DeleteVertexArrays(1, &m.vao);
              if (m.texture) gl.DeleteTextures(1, &m.texture);
              if (m.normal_map) gl.DeleteTextures(1, &m.normal_map);
          }) {}

    void CheckGl(const char* what) {
        const GLenum e = gl.GetError();
        if (e != GL_NO_ERROR) ThrowIo(std::string("OpenGL error ") + std::to_string(e) + " in " + what);
    }

    // `define` (a variant's "#define NAME\n", or "") goes after the source's #version line.
    GLuint Compile(GLenum type, const char* source, const char* define) {
        const GLuint s = gl.CreateShader(type);
        const char* version_end = std::strchr(source, '\n') + 1;
        const char* parts[3] = {source, define, version_end};
        const GLint lengths[3] = {static_cast<GLint>(version_end - source), -1, -1};
        gl.ShaderSource(s, 3, parts, lengths);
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

    GLuint Link(const char* vertex_source, const char* fragment_source, const char* define) {
        const GLuint vs = Compile(GL_VERTEX_SHADER, vertex_source, define);
        const GLuint fs = Compile(GL_FRAGMENT_SHADER, fragment_source, define);
        const GLuint p = gl.CreateProgram();
        gl.AttachShader(p, vs);
        gl.AttachShader(p, fs);
        gl.LinkProgram(p);
        gl.DeleteShader(vs);
        gl.DeleteShader(fs);
        GLint ok = 0;
        gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
        if (!ok) {
            char log[4096];
            gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
            ThrowIo(std::string("shader link failed: ") + log);
        }
        return p;
    }

    GLuint LightingProgram(bool environment, bool linear) {
        GLuint& program = lighting_program[environment][linear];
        if (program == 0) {
            const std::string defines = std::string(environment ? "#define BERRYSYNTH_ENVIRONMENT\n" : "") +
                                        (linear ? "#define BERRYSYNTH_LINEAR\n" : "");
            program = Link(kLightingVertexShader, kLightingFragmentShader, defines.c_str());
        }
        return program;
    }

    GLuint EnvironmentTexture(const std::shared_ptr<const scene::Panorama>& p) {
        if (p == environment_panorama) return environment_texture;
        if (environment_texture) gl.DeleteTextures(1, &environment_texture);
        const int levels = 1 + static_cast<int>(std::log2(std::max(p->width, p->height)));
        gl.CreateTextures(GL_TEXTURE_2D, 1, &environment_texture);
        gl.TextureStorage2D(environment_texture, levels, GL_SRGB8, p->width, p->height);
        gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
        gl.TextureSubImage2D(environment_texture, 0, 0, 0, p->width, p->height, GL_RGB, GL_UNSIGNED_BYTE, p->rgb.data());
        gl.GenerateTextureMipmap(environment_texture);
        gl.TextureParameteri(environment_texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        gl.TextureParameteri(environment_texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        gl.TextureParameteri(environment_texture, GL_TEXTURE_WRAP_S, GL_REPEAT);  // round the horizon
        gl.TextureParameteri(environment_texture, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        environment_panorama = p;
        CheckGl("environment upload");
        return environment_texture;
    }

    // The environment variant's own uniforms.
    void SetEnvironment(GLuint program, const scene::FrameDescription& frame, const Eigen::Isometry3d& camera_from_world) {
        const scene::FrameDescription::Environment& e = *frame.environment;
        const auto loc = [&](const char* name) { return gl.GetUniformLocation(program, name); };
        constexpr GLuint kEnvironmentUnit = 2;  // apart from the other samplers' units
        gl.Uniform1i(loc("environment_map"), kEnvironmentUnit);
        gl.BindTextureUnit(kEnvironmentUnit, EnvironmentTexture(e.panorama));
        // A pixel at the centre spans 1 / fx radians, a texel 2 pi / width: the level that
        // matches them, fixed for the frame (a level from screen derivatives would jump to the
        // smallest mip along the seam, where u wraps).
        const double texels_per_pixel = e.panorama->width / (2 * std::numbers::pi * frame.camera.fx);
        gl.Uniform1f(loc("environment_lod"), static_cast<float>(std::max(0.0, std::log2(texels_per_pixel))));
        const Eigen::Matrix3f environment_from_camera =
            (Eigen::AngleAxisd(-e.rotation_rad, Eigen::Vector3d::UnitZ()) * camera_from_world.linear().transpose())
                .cast<float>();
        gl.UniformMatrix3fv(loc("environment_from_camera"), 1, GL_FALSE, environment_from_camera.data());
        gl.Uniform1f(loc("environment_intensity"), e.intensity);
        std::array<Eigen::Vector3f, scene::kShCoefficients> sh;
        for (int k = 0; k < scene::kShCoefficients; ++k) sh[k] = e.panorama->ambient_sh[k] * (e.intensity * e.ambient);
        gl.Uniform3fv(loc("environment_sh"), scene::kShCoefficients, sh[0].data());
    }

    // Room for `layers` masks of the frame's size.
    void ReserveLitMasks(int layers) {
        if (layers <= lit_layers) return;
        if (lit_masks) gl.DeleteTextures(1, &lit_masks);
        gl.CreateTextures(GL_TEXTURE_2D_ARRAY, 1, &lit_masks);
        gl.TextureStorage3D(lit_masks, 1, GL_R8, width, height, layers);
        gl.TextureParameteri(lit_masks, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        gl.TextureParameteri(lit_masks, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        lit_layers = layers;
        CheckGl("shadow mask setup");
    }

    void Resize(int w, int h) {
        if (w == width && h == height) return;
        if (geometry_fbo) ReleaseFramebuffers();
        if (lit_masks) gl.DeleteTextures(1, &lit_masks);
        lit_masks = 0;
        lit_layers = 0;
        gl.CreateRenderbuffers(3, renderbuffers);
        gl.CreateTextures(GL_TEXTURE_2D, 1, &gbuffer);
        gl.TextureStorage2D(gbuffer, 1, GL_RGBA32UI, w, h);
        // Integer textures are incomplete with the default (linear) filters.
        gl.TextureParameteri(gbuffer, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        gl.TextureParameteri(gbuffer, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        gl.NamedRenderbufferStorage(renderbuffers[0], GL_DEPTH_COMPONENT32F, w, h);
        gl.NamedRenderbufferStorage(renderbuffers[1], GL_RGBA8, w, h);
        gl.NamedRenderbufferStorage(renderbuffers[2], GL_RGBA32F, w, h);
        gl.CreateFramebuffers(1, &geometry_fbo);
        gl.NamedFramebufferTexture(geometry_fbo, GL_COLOR_ATTACHMENT0, gbuffer, 0);
        gl.NamedFramebufferRenderbuffer(geometry_fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, renderbuffers[0]);
        gl.NamedFramebufferDrawBuffer(geometry_fbo, GL_COLOR_ATTACHMENT0);
        gl.CreateFramebuffers(1, &lighting_fbo);
        gl.NamedFramebufferRenderbuffer(lighting_fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, renderbuffers[1]);
        gl.CreateFramebuffers(1, &linear_fbo);
        gl.NamedFramebufferRenderbuffer(linear_fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, renderbuffers[2]);
        for (GLuint fb : {geometry_fbo, lighting_fbo, linear_fbo}) {
            if (gl.CheckNamedFramebufferStatus(fb, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
                ThrowIo("OpenGL framebuffer of " + std::to_string(w) + "x" + std::to_string(h) + " is incomplete");
            }
        }
        width = w;
        height = h;
        CheckGl("framebuffer setup");
    }

    void ReleaseFramebuffers() {
        const GLuint fbos[] = {geometry_fbo, lighting_fbo, linear_fbo};
        gl.DeleteFramebuffers(3, fbos);
        gl.DeleteTextures(1, &gbuffer);
        gl.DeleteRenderbuffers(3, renderbuffers);
    }

    void Draw(const GpuMesh& m) {
        if (m.cull_back_faces) {
            gl.Enable(GL_CULL_FACE);
        } else {
            gl.Disable(GL_CULL_FACE);
        }
        gl.BindVertexArray(m.vao);
        gl.DrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
    }

    const GpuMesh& Upload(const scene::Asset& asset) { return meshes.Get(asset.id, [&] { return MakeGpuMesh(asset.mesh); }); }

    GpuMesh MakeGpuMesh(const scene::Mesh& m) {
        GpuMesh g;
        g.material = m.material;
        g.bounds = scene::ComputeBounds(m);
        // Through a textured mesh's holes its inside shows, as the ray cast sees it.
        g.cull_back_faces = !(m.texture && m.texture->HasHoles()) && scene::IsClosedOutward(m);
        g.index_count = static_cast<GLsizei>(3 * m.triangles.size());
        gl.CreateVertexArrays(1, &g.vao);
        gl.CreateBuffers(6, g.buffers);
        const std::vector<Eigen::Vector3f>* attributes[3] = {&m.positions, &m.normals, &m.colors};
        for (GLuint a = 0; a < 3; ++a) {
            BERRYSYNTH_CHECK(attributes[a]->size() == m.positions.size());
            gl.NamedBufferStorage(g.buffers[a], attributes[a]->size() * sizeof(Eigen::Vector3f), attributes[a]->data(), 0);
            gl.VertexArrayVertexBuffer(g.vao, a, g.buffers[a], 0, sizeof(Eigen::Vector3f));
            gl.EnableVertexArrayAttrib(g.vao, a);
            gl.VertexArrayAttribFormat(g.vao, a, 3, GL_FLOAT, GL_FALSE, 0);
            gl.VertexArrayAttribBinding(g.vao, a, a);
        }
        if (m.texture) {
            BERRYSYNTH_CHECK(m.uvs.size() == m.positions.size());
            gl.NamedBufferStorage(g.buffers[3], m.uvs.size() * sizeof(Eigen::Vector2f), m.uvs.data(), 0);
            gl.VertexArrayVertexBuffer(g.vao, 3, g.buffers[3], 0, sizeof(Eigen::Vector2f));
            gl.EnableVertexArrayAttrib(g.vao, 3);
            gl.VertexArrayAttribFormat(g.vao, 3, 2, GL_FLOAT, GL_FALSE, 0);
            gl.VertexArrayAttribBinding(g.vao, 3, 3);
            const scene::Texture& t = *m.texture;
            const bool holes = t.HasHoles();
            g.variant = holes ? (m.normal_map ? kHolesNormalMap : kHoles) : (m.normal_map ? kTexturedNormalMap : kTextured);
            const int levels = holes ? 1 : 1 + static_cast<int>(std::log2(std::max(t.width, t.height)));
            gl.CreateTextures(GL_TEXTURE_2D, 1, &g.texture);
            gl.TextureStorage2D(g.texture, levels, GL_SRGB8_ALPHA8, t.width, t.height);
            gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
            gl.TextureSubImage2D(g.texture, 0, 0, 0, t.width, t.height, GL_RGBA, GL_UNSIGNED_BYTE, t.rgba.data());
            if (!holes) {
                gl.GenerateTextureMipmap(g.texture);
                gl.TextureParameteri(g.texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
                gl.TextureParameteri(g.texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            }
        }
        if (m.normal_map) {
            BERRYSYNTH_CHECK(m.texture);
            const std::vector<Eigen::Vector4f> tangents = scene::ComputeTangents(m);
            gl.NamedBufferStorage(g.buffers[5], tangents.size() * sizeof(Eigen::Vector4f), tangents.data(), 0);
            gl.VertexArrayVertexBuffer(g.vao, 5, g.buffers[5], 0, sizeof(Eigen::Vector4f));
            gl.EnableVertexArrayAttrib(g.vao, 5);
            gl.VertexArrayAttribFormat(g.vao, 5, 4, GL_FLOAT, GL_FALSE, 0);
            gl.VertexArrayAttribBinding(g.vao, 5, 5);
            const scene::Texture& t = *m.normal_map;
            gl.CreateTextures(GL_TEXTURE_2D, 1, &g.normal_map);
            gl.TextureStorage2D(g.normal_map, 1 + static_cast<int>(std::log2(std::max(t.width, t.height))), GL_RGBA8, t.width, t.height);
            gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
            gl.TextureSubImage2D(g.normal_map, 0, 0, 0, t.width, t.height, GL_RGBA, GL_UNSIGNED_BYTE, t.rgba.data());
            gl.GenerateTextureMipmap(g.normal_map);
            gl.TextureParameteri(g.normal_map, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
            gl.TextureParameteri(g.normal_map, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        }
        gl.NamedBufferStorage(g.buffers[4], m.triangles.size() * sizeof(Eigen::Vector3i), m.triangles.data(), 0);
        gl.VertexArrayElementBuffer(g.vao, g.buffers[4]);
        CheckGl("mesh upload");
        return g;
    }
};

Rasterizer::Rasterizer(GlContext& context) : impl_(std::make_unique<Impl>(context)) {
    for (int v = 0; v < kVariants; ++v) impl_->geometry_program[v] = impl_->Link(kVertexShader, kGeometryFragmentShader, kVariantDefines[v]);
    impl_->gl.CreateVertexArrays(1, &impl_->empty_vao);
}

Rasterizer::~Rasterizer() {
    Gl& gl = impl_->gl;
    if (impl_->geometry_fbo) impl_->ReleaseFramebuffers();
    gl.DeleteVertexArrays(1, &impl_->empty_vao);
    if (impl_->lit_masks) gl.DeleteTextures(1, &impl_->lit_masks);
    if (impl_->environment_texture) gl.DeleteTextures(1, &impl_->environment_texture);
    for (const GLuint program : impl_->geometry_program) gl.DeleteProgram(program);
    for (const auto& programs : impl_->lighting_program) {
        for (const GLuint program : programs) {
            if (program) gl.DeleteProgram(program);
        }
    }
}

void Rasterizer::Prepare(const scene::Asset& asset) {
    impl_->context.MakeCurrent();
    impl_->Upload(asset);
}

void Rasterizer::DrawGeometry(const scene::FrameDescription& frame) {
    Impl& r = *impl_;
    Gl& gl = r.gl;
    const scene::CameraIntrinsics& k = frame.camera;
    r.context.MakeCurrent();
    r.Resize(k.width, k.height);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    // The camera looks along +z of a right-handed frame (OpenCV's convention), which mirrors
    // OpenGL's: faces wound counter-clockwise seen from outside reach the window clockwise.
    gl.FrontFace(GL_CW);
    gl.Disable(GL_CULL_FACE);

    const Eigen::Isometry3d camera_from_world = frame.world_from_camera.inverse();

    // Geometry pass.
    gl.BindFramebuffer(GL_FRAMEBUFFER, r.geometry_fbo);
    gl.Viewport(0, 0, k.width, k.height);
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

    const GLuint zero[4] = {0, 0, 0, 0};
    const float far_depth = 1.0f;
    // Albedo and normals are read only where z says something was drawn.
    gl.ClearNamedFramebufferuiv(r.geometry_fbo, GL_COLOR, 0, zero);
    gl.ClearNamedFramebufferfv(r.geometry_fbo, GL_DEPTH, 0, &far_depth);

    // Nearest first, so that the depth test rejects hidden fragments before they are written;
    // meshes with holes last, whose discarding program tests depth late.
    std::vector<const scene::Instance*> order;
    for (const scene::Instance& inst : frame.instances) order.push_back(&inst);
    const auto depth = [&](const scene::Instance* inst) { return (camera_from_world * inst->world_from_object.translation()).z(); };
    std::sort(order.begin(), order.end(), [&](const auto* a, const auto* b) { return depth(a) < depth(b); });
    for (int variant = 0; variant < kVariants; ++variant) {
        const GLuint program = r.geometry_program[variant];
        gl.UseProgram(program);
        const auto geometry_loc = [&](const char* name) { return gl.GetUniformLocation(program, name); };
        gl.UniformMatrix4fv(geometry_loc("clip_from_camera"), 1, GL_FALSE, clip_from_camera.data());
        const GLint camera_from_object_loc = geometry_loc("camera_from_object");
        const GLint normal_loc = geometry_loc("normal_camera_from_object");
        const GLint roughness_loc = geometry_loc("roughness");
        const GLint specular_loc = geometry_loc("specular");
        const GLint has_color_loc = geometry_loc("has_color");
        const GLint color_loc = geometry_loc("override_color");
        const GLint tint_loc = geometry_loc("tint");
        if (variant != kPlain) gl.Uniform1i(geometry_loc("albedo_map"), kAlbedoUnit);
        if (variant == kTexturedNormalMap || variant == kHolesNormalMap) gl.Uniform1i(geometry_loc("normal_map"), kNormalMapUnit);
        for (const scene::Instance* instance : order) {
            const scene::Instance& inst = *instance;
            const GpuMesh& m = r.Upload(*inst.asset);
            if (m.variant != variant) continue;
            const Eigen::Isometry3d camera_from_object = camera_from_world * inst.world_from_object;
            const Eigen::Matrix4f mv = camera_from_object.matrix().cast<float>();
            const Eigen::Matrix3f nm = camera_from_object.linear().inverse().transpose().cast<float>();
            gl.UniformMatrix4fv(camera_from_object_loc, 1, GL_FALSE, mv.data());
            gl.UniformMatrix3fv(normal_loc, 1, GL_FALSE, nm.data());
            gl.Uniform1f(roughness_loc, inst.material.roughness.value_or(m.material.roughness));
            gl.Uniform1f(specular_loc, inst.material.specular.value_or(m.material.specular));
            const scene::MaterialOverride& o = inst.material;
            gl.Uniform1i(has_color_loc, o.color.has_value());
            gl.Uniform3fv(color_loc, 1, o.color.value_or(Eigen::Vector3f::Zero()).data());
            gl.Uniform3fv(tint_loc, 1, o.tint.data());
            if (variant != kPlain) gl.BindTextureUnit(kAlbedoUnit, m.texture);
            if (m.normal_map) gl.BindTextureUnit(kNormalMapUnit, m.normal_map);
            r.Draw(m);
        }
    }
    gl.Disable(GL_CULL_FACE);
    r.CheckGl("geometry pass");
    r.meshes.EndFrame();
    // llvmpipe rasterises the pass on its threads from here, while the caller waits for the masks.
    gl.Flush();
}

void Rasterizer::Shade(const scene::FrameDescription& frame, const std::vector<cv::Mat>& lit, cv::Mat& color_bgr, cv::Mat& depth_m) {
    Impl& r = *impl_;
    Gl& gl = r.gl;
    const scene::CameraIntrinsics& k = frame.camera;
    BERRYSYNTH_CHECK(k.width == r.width && k.height == r.height);
    r.context.MakeCurrent();
    const Eigen::Isometry3d camera_from_world = frame.world_from_camera.inverse();
    // Lighting pass.
    const bool linear = frame.color_sensor && ActsOnLight(*frame.color_sensor);
    const GLuint colour_fbo = linear ? r.linear_fbo : r.lighting_fbo;
    gl.BindFramebuffer(GL_FRAMEBUFFER, colour_fbo);
    gl.Disable(GL_DEPTH_TEST);
    const GLuint program = r.LightingProgram(frame.environment.has_value(), linear);
    gl.UseProgram(program);
    const auto loc = [&](const char* name) { return gl.GetUniformLocation(program, name); };
    gl.BindTextureUnit(1, r.gbuffer);
    gl.Uniform1i(loc("gbuffer"), 1);
    // Alpha 0 outside the shaded rectangle below: the background's.
    const float transparent[4] = {0, 0, 0, 0};
    gl.ClearNamedFramebufferfv(colour_fbo, GL_COLOR, 0, transparent);
    const float intrinsics[4] = {static_cast<float>(k.fx), static_cast<float>(k.fy), static_cast<float>(k.cx), static_cast<float>(k.cy)};
    gl.Uniform4fv(loc("intrinsics"), 1, intrinsics);
    const Eigen::Vector3f up_cam = (camera_from_world.linear() * Eigen::Vector3d::UnitZ()).cast<float>();
    gl.Uniform3fv(loc("up_cam"), 1, up_cam.data());
    gl.Uniform3fv(loc("ambient_sky"), 1, frame.ambient_sky.data());
    gl.Uniform3fv(loc("ambient_ground"), 1, frame.ambient_ground.data());
    const Eigen::Vector3f gain = frame.color_sensor ? frame.color_sensor->gain_rgb : Eigen::Vector3f::Ones();
    gl.Uniform3fv(loc("gain_rgb"), 1, gain.data());
    if (frame.environment) r.SetEnvironment(program, frame, camera_from_world);
    const int light_count = std::min<int>(kMaxLights, static_cast<int>(frame.lights.size()));
    gl.Uniform1i(loc("light_count"), light_count);
    GLint lit_layer[kMaxLights];
    std::fill(std::begin(lit_layer), std::end(lit_layer), -1);
    int layers = 0;
    for (int i = 0; i < light_count; ++i) {
        if (frame.lights[i].shadows) lit_layer[i] = layers++;
    }
    // In RayCaster::Begin's order: the lights', the translucency's, the ambient occlusion's.
    const int translucency_layer = scene::AnyTranslucent(frame) ? layers++ : -1;
    const int occlusion_layer = frame.quality.occlusion_rays > 0 ? layers++ : -1;
    BERRYSYNTH_CHECK(lit.size() >= static_cast<size_t>(layers));
    r.ReserveLitMasks(std::max(layers, 1));
    gl.Uniform1i(loc("occlusion_layer"), occlusion_layer);
    gl.Uniform1i(loc("translucency_layer"), translucency_layer);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (int layer = 0; layer < layers; ++layer) {
        BERRYSYNTH_CHECK(lit[layer].type() == CV_8U && lit[layer].cols == k.width && lit[layer].rows == k.height && lit[layer].isContinuous());
        gl.TextureSubImage3D(r.lit_masks, 0, 0, 0, layer, k.width, k.height, 1, GL_RED, GL_UNSIGNED_BYTE, lit[layer].data);
    }
    gl.Uniform1iv(loc("lit_layer"), kMaxLights, lit_layer);
    gl.BindTextureUnit(0, r.lit_masks);
    gl.Uniform1i(loc("lit_masks"), 0);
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
    gl.BindVertexArray(r.empty_vao);
    // The lighting pass shades only the image rectangle that the instances' bounds cover (all of
    // it when a bound reaches behind the camera).
    Eigen::AlignedBox2d drawn;
    bool drawn_everywhere = frame.environment.has_value();  // the panorama is shaded too
    for (const scene::Instance& inst : frame.instances) {
        const scene::Bounds& b = r.Upload(*inst.asset).bounds;
        for (int i = 0; i < 8; ++i) {
            const Eigen::Vector3d c(i & 1 ? b.max.x() : b.min.x(), i & 2 ? b.max.y() : b.min.y(), i & 4 ? b.max.z() : b.min.z());
            const Eigen::Vector3d p = camera_from_world * (inst.world_from_object * c);
            if (p.z() < kNearM) drawn_everywhere = true;
            else drawn.extend(Eigen::Vector2d(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy));
        }
    }
    const cv::Rect frame_rect(0, 0, k.width, k.height);
    cv::Rect shaded = drawn_everywhere ? frame_rect : cv::Rect();  // empty when nothing is drawn
    if (!drawn_everywhere && !drawn.isEmpty()) {
        const Eigen::Vector2d lo = drawn.min().cwiseMax(0.0).cwiseMin(Eigen::Vector2d(k.width, k.height)).array().floor();
        const Eigen::Vector2d hi = drawn.max().cwiseMax(0.0).cwiseMin(Eigen::Vector2d(k.width, k.height)).array().ceil();
        shaded = cv::Rect(cv::Point(static_cast<int>(lo.x()), static_cast<int>(lo.y())), cv::Point(static_cast<int>(hi.x()) + 1, static_cast<int>(hi.y()) + 1)) & frame_rect;
    }
    gl.Enable(GL_SCISSOR_TEST);
    gl.Scissor(shaded.x, shaded.y, shaded.width, shaded.height);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
    gl.Disable(GL_SCISSOR_TEST);
    r.CheckGl("lighting pass");

    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    cv::Mat& rgba = linear ? r.rgba_linear : r.rgba;
    rgba.create(k.height, k.width, linear ? CV_32FC4 : CV_8UC4);
    gl.NamedFramebufferReadBuffer(colour_fbo, GL_COLOR_ATTACHMENT0);
    gl.ReadPixels(0, 0, k.width, k.height, GL_RGBA, linear ? GL_FLOAT : GL_UNSIGNED_BYTE, rgba.data);
    depth_m.create(k.height, k.width, CV_32F);
    gl.BindFramebuffer(GL_FRAMEBUFFER, r.geometry_fbo);
    gl.NamedFramebufferReadBuffer(r.geometry_fbo, GL_COLOR_ATTACHMENT0);
    gl.ReadPixels(0, 0, k.width, k.height, GL_RED_INTEGER, GL_UNSIGNED_INT, depth_m.data);  // the float's bits
    r.CheckGl("read back");
    // Background pixels (alpha 0) get the sky colour or the backdrop picture, through the
    // sensor's gain like the shaded pixels; the rest swap RGBA to BGR.
    const cv::Mat* picture = frame.background_image ? &r.backdrop.Covering(*frame.background_image, k.width, k.height) : nullptr;
    if (linear) {
        color_bgr.create(k.height, k.width, CV_32FC3);
        const Eigen::Vector3f bg = frame.background.cwiseProduct(gain);
        std::array<std::array<float, 256>, 3> picture_linear;  // per BGR channel
        for (int c = 0; c < 3; ++c) {
            for (int v = 0; v < 256; ++v) picture_linear[c][v] = scene::Srgb8ToLinear()[v] * gain[2 - c];
        }
        ComposeBackground(rgba, picture, picture_linear, cv::Vec3f(bg.z(), bg.y(), bg.x()), color_bgr);
        return;
    }
    color_bgr.create(k.height, k.width, CV_8UC3);
    const Eigen::Vector3f bg = frame.background.cwiseProduct(gain);
    const cv::Vec3b sky(scene::LinearToSrgb8(bg.z()), scene::LinearToSrgb8(bg.y()), scene::LinearToSrgb8(bg.x()));
    std::array<std::array<uint8_t, 256>, 3> picture_gain;  // per BGR channel
    for (int c = 0; c < 3; ++c) {
        for (int v = 0; v < 256; ++v) picture_gain[c][v] = gain[2 - c] == 1 ? v : scene::LinearToSrgb8(scene::Srgb8ToLinear()[v] * gain[2 - c]);
    }
    ComposeBackground(rgba, picture, picture_gain, sky, color_bgr);
}

}  // namespace berrysynth::renderer
