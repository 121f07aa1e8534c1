#include "render/gl_context.h"

#include <GL/osmesa.h>

#include <vector>

#include "util/error.h"

namespace sleight {

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  // OSMesa needs a colour buffer to make a context current; we draw into
  // framebuffer objects, so a single pixel does.
  std::vector<unsigned char> dummy = std::vector<unsigned char>(4);
};

GlContext::GlContext() : impl_(std::make_unique<Impl>()) {
  // llvmpipe's own raster threads cost more than they give on small frames
  // (LP_NUM_THREADS=0 measured about 2x faster); we parallelise with one
  // context per thread instead. The thread count is the process's:
  // ConfigureProcessDefaults() (util/process_defaults.h) asks for none, and
  // the program's main() calls it.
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
  if (!impl_->context)
    throw ResourceError("OSMesa could not create an OpenGL 4.5 core context");
  MakeCurrent();
}

GlContext::~GlContext() {
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

void GlContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(impl_->context, impl_->dummy.data(), GL_UNSIGNED_BYTE, 1, 1))
    throw ResourceError("OSMesa could not make its context current");
}

void GlContext::EnsureCurrent() {
  if (OSMesaGetCurrentContext() != impl_->context) MakeCurrent();
}

}  // namespace sleight
