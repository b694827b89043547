#pragma once
// Per-thread scratch buffers, reached once per call. A function-local thread_local costs nothing
// in an executable (the linker turns each access into one register read), but in a shared library
// — the Python module links these libraries into one — every access calls __tls_get_addr, and
// the compiler recomputes the address at each use inside a loop instead of keeping it in a
// register (the wave fit ran 7 % slower from Python for that alone). Returned from a function
// that is never inlined, the reference is an ordinary pointer.
//
//   struct RampScratch { std::vector<double> sq, prefix; };
//   RampScratch& work = core::thread_scratch<RampScratch>();
//
// Each caller names its own struct, so no two callers share buffers.
namespace scincus::core {

template <class Scratch>
[[gnu::noinline]] Scratch& thread_scratch() {
  thread_local Scratch scratch;
  return scratch;
}

}  // namespace scincus::core
