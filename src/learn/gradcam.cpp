#include "hns/learn/gradcam.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "checkpoint.hpp"
#include "hns/data/dataset.hpp"
#include "hns/learn/errors.hpp"
#include "hns/render/observer.hpp"
#include "hns/util/files.hpp"

namespace fs = std::filesystem;

namespace hns {

namespace {

// layer4's activations (kept with their gradient) and the prediction.
std::pair<torch::Tensor, torch::Tensor> forward_keeping_layer4(PolicyNet& net, const torch::Tensor& x) {
  Encoder& e = net->encoder;
  torch::Tensor y = torch::max_pool2d(torch::relu(e->bn1(e->conv1(x))), 3, 2, 1);
  y = e->layer3->forward(e->layer2->forward(e->layer1->forward(y)));
  torch::Tensor a = e->layer4->forward(y);
  a.retain_grad();
  const torch::Tensor out = net->head(torch::adaptive_avg_pool2d(a, {1, 1}).flatten(1));
  return {a, out};
}

cv::Mat overlay(const torch::Tensor& cam, const uint8_t* stack, int frames, int size, int out_size) {
  // The newest frame's RGB planes.
  const size_t plane = static_cast<size_t>(size) * size;
  cv::Mat rgb(size, size, CV_8UC3);
  for (size_t p = 0; p < plane; ++p)
    for (int c = 0; c < 3; ++c) rgb.data[p * 3 + c] = stack[((frames - 1) * 4 + c) * plane + p];
  cv::Mat bgr, big;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::resize(bgr, big, cv::Size(out_size, out_size), 0, 0, cv::INTER_NEAREST);
  const torch::Tensor up = torch::upsample_bilinear2d(cam.unsqueeze(0).unsqueeze(0), {out_size, out_size}, false)
                               .squeeze()
                               .mul(255)
                               .clamp(0, 255)
                               .to(torch::kUInt8)
                               .contiguous();
  cv::Mat heat(out_size, out_size, CV_8UC1, up.data_ptr<uint8_t>()), colour;
  cv::applyColorMap(heat, colour, cv::COLORMAP_JET);
  cv::Mat blended;
  cv::addWeighted(big, 0.55, colour, 0.45, 0.0, blended);
  return blended;
}

}  // namespace

int gradcam(const GradcamRequest& r, const Config& cfg) {
  const std::string file = policy_file(r.policy);
  CheckpointMeta meta;
  PolicyNet net = load_checkpoint(file, &meta);
  if (meta.kind != NetKind::Single || meta.outputs != 2)
    throw TrainError(file + ": Grad-CAM needs a single-encoder position policy (IL, IL-Long, PE-T), not " + meta.stage);
  check_input_spec(meta, cfg.observation, file);
  net->eval();
  DatasetReader reader(r.data);
  if (r.episode < 0 || r.episode >= static_cast<int>(reader.episodes().size()))
    throw DatasetError(r.data + ": --episode " + std::to_string(r.episode) + " out of range");
  const EpisodeRecord record = reader.read(static_cast<size_t>(r.episode));
  if (r.seeker < 0 || r.seeker >= record.seekers()) throw DatasetError(r.data + ": --seeker out of range");
  fs::create_directories(r.out);

  TeamObserver observer(cfg.sim, cfg.observation);
  std::vector<uint8_t> stack;
  int written = 0;
  replay_observed(record, observer, [&](int t, TeamObserver& o) {
    if (t % r.every != 0 || t >= record.num_steps) return;
    stack.resize(o.stack_bytes());
    o.stack(r.seeker, stack.data());
    const torch::Tensor x = to_input(stack.data(), 1, meta.channels, meta.size, torch::kCPU);
    auto [activations, out] = forward_keeping_layer4(net, x);
    // The predicted move, projected on its own direction: "where am I going, and why".
    const Vec2 here = record.seeker_pose(t, r.seeker).position;
    const torch::Tensor move = out - torch::tensor({float(here.x()), float(here.y())}).unsqueeze(0);
    const torch::Tensor target = (move * move.detach() / (move.detach().norm() + 1e-6)).sum();
    target.backward();
    const torch::Tensor weights = activations.grad().mean({2, 3}, true);
    torch::Tensor cam = torch::relu((weights * activations).sum(1)).squeeze(0).detach();
    cam = cam / (cam.max() + 1e-8);
    char name[64];
    std::snprintf(name, sizeof name, "/step_%05d.png", t);
    std::vector<uint8_t> png;
    if (!cv::imencode(".png", overlay(cam, stack.data(), meta.frames, meta.size, r.size), png))
      throw TrainError("cannot encode an overlay as PNG");
    write_file_atomically(r.out + name, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    ++written;
  });
  return written;
}

}  // namespace hns
