#pragma once
// Worker threads that sleep when they wait, for the commands that train or infer.
//
// libgomp (LibTorch's OpenMP) spins its idle workers for a while (GOMP_SPINCOUNT
// 300000) before they sleep. Beside another busy process on these 2 cores the
// spinning workers take the cores that both jobs' threads are waiting for:
// `hns bench train --sizes 32` ran at 0.14x of its idle rate beside a 2-thread
// `hns train`, and at 0.56-0.64x with passive workers; alone, passive was within
// noise of spinning (scripts/bench_contention).
// OpenBLAS (LibTorch's matrix products: the heads and the dense small
// convolutions) spins its worker for 2^28 cycles after each product, calling
// sched_yield: a third of a learned-team evaluation's CPU time went there, taken
// from the OpenMP threads and the simulator. With OPENBLAS_THREAD_TIMEOUT=4 its
// worker sleeps at once: `hns eval --setting 3v3 --episodes 20` of IL-Long took
// 23-24 s instead of 32-33 s, the same JSON.
// glibc's malloc asks for transparent huge pages for its heap (GLIBC_TUNABLES=
// glibc.malloc.hugetlb=1, glibc 2.35 and later; older ones ignore it): a step's
// fresh buffers fault in 2 MiB at a time instead of 4 KiB (`scripts/bench_pytorch
// 40 8 2`, end to end: fp32 337 -> 384 samples/s, bf16 426 -> 485; docs/speed.md).
// How threads wait, and where memory lies, change nothing that is computed. Both
// libraries and glibc read their variables once, as they load, before main (and
// libc's start-up resets the environment a pre-main hook could set), so a LibTorch
// command without them starts itself again with OMP_WAIT_POLICY=PASSIVE,
// OPENBLAS_THREAD_TIMEOUT=4 and GLIBC_TUNABLES=glibc.malloc.hugetlb=1
// (about a second of start-up, on commands that run for minutes). A user's own
// OMP_WAIT_POLICY, GOMP_SPINCOUNT, OPENBLAS_THREAD_TIMEOUT or GLIBC_TUNABLES is kept.

namespace hns::cli {

void prefer_passive_workers(int argc, char** argv);

}  // namespace hns::cli
