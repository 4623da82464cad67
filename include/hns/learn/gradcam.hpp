#pragma once
// `hns analyze gradcam`: where a policy looks (learning.md "Grad-CAM").
//
// Grad-CAM on ResNet-18's last block: the gradient of the predicted move (the
// prediction's displacement from the seeker, along itself) weights layer4's
// activation maps; the map is overlaid on the seeker's newest input frame.
#include <string>

#include "hns/config/config.hpp"

namespace hns {

struct GradcamRequest {
  std::string policy;  // run folder or checkpoint (IL, IL-Long or PE-T kinds)
  std::string data;    // hns dataset
  int episode = 0;     // in file order
  int seeker = 0;
  std::string out;     // folder of PNGs
  int every = 25;      // decision steps between overlays
  int size = 512;      // output pixels
};

// Writes out/step_NNNNN.png overlays; returns how many.
int gradcam(const GradcamRequest& request, const Config& cfg);

}  // namespace hns
