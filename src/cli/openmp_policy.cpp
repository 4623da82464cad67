#include "openmp_policy.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace hns::cli {

namespace {

// The commands that run LibTorch's OpenMP threads for long.
bool runs_torch(int argc, char** argv) {
  if (argc < 2) return false;
  const char* command = argv[1];
  if (!std::strcmp(command, "train") || !std::strcmp(command, "eval") || !std::strcmp(command, "analyze")) return true;
  if (!std::strcmp(command, "bench") && argc > 2)
    return !std::strcmp(argv[2], "train") || !std::strcmp(argv[2], "infer");
  for (int i = 2; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--policy") && std::strcmp(argv[i + 1], "heuristic")) return true;
  return false;
}

}  // namespace

void prefer_passive_openmp(int argc, char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT") || !runs_torch(argc, argv)) return;
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  execv("/proc/self/exe", argv);
  // Not re-executed (no /proc): run on with libgomp's default.
}

}  // namespace hns::cli
