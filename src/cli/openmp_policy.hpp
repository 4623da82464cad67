#pragma once
// OpenMP workers that sleep when they wait, for the commands that train or infer.
//
// libgomp (LibTorch's OpenMP) spins its idle workers for a while (GOMP_SPINCOUNT
// 300000) before they sleep. Beside another busy process on these 2 cores the
// spinning workers take the cores that both jobs' threads are waiting for:
// `hns bench train --sizes 32` ran at 0.14x of its idle rate beside a 2-thread
// `hns train`, and at 0.56-0.64x with passive workers; alone, passive was within
// noise of spinning (scripts/bench_contention). How threads wait changes nothing
// that is computed. libgomp reads OMP_WAIT_POLICY once, as it loads, before
// main (and libc's start-up resets the environment a pre-main hook could set),
// so a LibTorch command without the variable starts itself again with
// OMP_WAIT_POLICY=PASSIVE (about a second of start-up, on commands that run
// for minutes). A user's own OMP_WAIT_POLICY or GOMP_SPINCOUNT is kept.

namespace hns::cli {

void prefer_passive_openmp(int argc, char** argv);

}  // namespace hns::cli
