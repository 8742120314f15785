// An off-screen OpenGL 4.5 core context (OSMesa, llvmpipe). The only file that includes OSMesa.
#pragma once

#include <memory>

namespace berrysynth::renderer {

class GlContext {
public:
    // `threads`: llvmpipe's rasteriser threads (LP_NUM_THREADS), set unless the user did.
    explicit GlContext(int threads);
    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    // Makes the context current on the calling thread.
    void MakeCurrent();
    // A GL entry point by name; throws Error when the driver lacks it.
    void* ProcAddress(const char* name) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace berrysynth::renderer
