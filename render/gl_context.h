// One headless OSMesa OpenGL 4.5 core context, owned by one thread. OSMesa's
// types stay inside gl_context.cc.
#pragma once

#include <memory>

namespace sleight {

class GlContext {
 public:
  // Creates the context and makes it current on the calling thread. Throws
  // ResourceError if OSMesa cannot give a 4.5 core context.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on the calling thread again.
  void MakeCurrent();
  // The same, unless it already is (several contexts may share a thread).
  void EnsureCurrent();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sleight
