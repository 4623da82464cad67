// Box2D's step profiler, switched off for the hns executable.
//
// Box2D 2.4's b2World::Step times each of its phases with b2Timer (10 or more
// gettimeofday calls per physics step) to fill b2Profile, which hns never reads.
// Where the clock is not served by the vDSO (virtual machines such as the ones
// hns was measured on) each call is a system call: `perf` put them at about a
// sixth of `hns bench sim`. Debian's libbox2d calls b2Timer through its PLT, so
// these definitions in the executable take the library's place (ELF symbol
// interposition; the executable exports them, see CMakeLists.txt). Timing does
// not touch the physics: same worlds, same bytes (scripts/outputs_digest).
#include <box2d/b2_timer.h>

b2Timer::b2Timer() : m_start_sec(0), m_start_usec(0) {}

void b2Timer::Reset() {}

float b2Timer::GetMilliseconds() const { return 0.0f; }
