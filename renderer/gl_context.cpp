#include "renderer/gl_context.h"

#include <GL/osmesa.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "scene/error.h"

namespace berrysynth::renderer {

struct GlContext::Impl {
    OSMesaContext context = nullptr;
    // OSMesa needs a colour buffer to make a context current; drawing goes to FBOs instead.
    std::vector<unsigned char> dummy = std::vector<unsigned char>(4 * 4 * 4);
};

GlContext::GlContext(int threads) : impl_(std::make_unique<Impl>()) {
    // llvmpipe reads LP_NUM_THREADS when the context is created; 0 would mean "all cores",
    // which fights with berrysynth's own threads.
    setenv("LP_NUM_THREADS", std::to_string(std::max(1, threads)).c_str(), /*overwrite=*/0);
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           4,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           5,
                           0};
    impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (impl_->context == nullptr) {
        ThrowIo("OSMesa could not create an OpenGL 4.5 core context (is Mesa's libosmesa6 >= 20 installed?)");
    }
    MakeCurrent();
}

GlContext::~GlContext() { OSMesaDestroyContext(impl_->context); }

void GlContext::MakeCurrent() {
    if (!OSMesaMakeCurrent(impl_->context, impl_->dummy.data(), GL_UNSIGNED_BYTE, 4, 4)) {
        ThrowIo("OSMesaMakeCurrent failed");
    }
}

void* GlContext::ProcAddress(const char* name) const {
    void* p = reinterpret_cast<void*>(OSMesaGetProcAddress(name));
    if (p == nullptr) ThrowIo(std::string("OpenGL function ") + name + " is missing from OSMesa");
    return p;
}

}  // namespace berrysynth::renderer
