// A compiler barrier for data shared with interrupt handlers.
//
// The UART rings, the TWI buffers and the servo schedules are plain memory handed between the
// main loop and a handler by a volatile index or flag. volatile orders only the volatile
// accesses themselves: the compiler may still move the plain data accesses across them (and
// with whole-program inlining, LTO, it does). A barrier at each hand-over keeps the data
// written before the flag that publishes it, and read after the flag that announces it.
#pragma once

namespace gl {
namespace avr {

inline void compiler_barrier() { __asm__ __volatile__("" ::: "memory"); }

}  // namespace avr
}  // namespace gl
