#include "openmp_policy.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <initializer_list>

namespace hns::cli {

namespace {

// The value of `--policy X`, `--policy=X` or an `eval.policy=X` / `collect.policy=X`
// override at argv[i], or null.
const char* policy_at(int argc, char** argv, int i) {
  for (const char* prefix : {"--policy=", "eval.policy=", "collect.policy="})
    if (!std::strncmp(argv[i], prefix, std::strlen(prefix))) return argv[i] + std::strlen(prefix);
  return !std::strcmp(argv[i], "--policy") && i + 1 < argc ? argv[i + 1] : nullptr;
}

// The commands that run LibTorch's OpenMP threads for long: training, analysis,
// the learning benchmarks, and anything given a learned policy on the command
// line (a policy named only in a YAML file is not seen here).
bool runs_torch(int argc, char** argv) {
  if (argc < 2) return false;
  const char* command = argv[1];
  if (!std::strcmp(command, "train") || !std::strcmp(command, "analyze")) return true;
  if (!std::strcmp(command, "bench") && argc > 2)
    return !std::strcmp(argv[2], "train") || !std::strcmp(argv[2], "infer");
  for (int i = 2; i < argc; ++i)
    if (const char* policy = policy_at(argc, argv, i); policy && std::strcmp(policy, "heuristic")) return true;
  return false;
}

}  // namespace

void prefer_passive_workers(int argc, char** argv) {
  if (!runs_torch(argc, argv)) return;
  bool changed = false;
  if (!std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT")) {
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    changed = true;
  }
  // 2^4 cycles of spinning (OpenBLAS's minimum) instead of its default 2^28.
  if (!std::getenv("OPENBLAS_THREAD_TIMEOUT") && !std::getenv("GOTO_THREAD_TIMEOUT")) {
    setenv("OPENBLAS_THREAD_TIMEOUT", "4", 1);
    changed = true;
  }
  // glibc's heap on transparent huge pages (madvise mode, as Debian sets it):
  // every first touch of a training step's buffers was a 4 KiB page fault, in the
  // cold steps and wherever a step outgrew the memory freed before it.
  if (!std::getenv("GLIBC_TUNABLES")) {
    setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1);
    changed = true;
  }
  if (changed) execv("/proc/self/exe", argv);
  // Not re-executed (no /proc): run on with the libraries' defaults.
}

}  // namespace hns::cli
