#include "int8_calibration.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hns/util/files.hpp"
#include "hns/util/hash.hpp"

namespace hns {

namespace {
using Json = nlohmann::json;

// "<bytes>:<FNV-1a hex>" of a file.
std::string file_digest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  uint64_t hash = kFnv1aBasis, bytes = 0;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    const auto n = static_cast<size_t>(in.gcount());
    hash = fnv1a(buffer, n, hash);
    bytes += n;
  }
  char text[64];
  std::snprintf(text, sizeof text, "%llu:%016llx", static_cast<unsigned long long>(bytes),
                static_cast<unsigned long long>(hash));
  return text;
}

// Floats through JSON's doubles: exact both ways.
Json to_json(const Int8Ranges& r) {
  return {{"stem", r.stem}, {"hidden", r.hidden}, {"shortcut", r.shortcut}, {"out", r.out}};
}
Int8Ranges ranges_of(const Json& j) {
  Int8Ranges r;
  r.stem = j.at("stem").get<float>();
  r.hidden = j.at("hidden").get<std::vector<float>>();
  r.shortcut = j.at("shortcut").get<std::vector<float>>();
  r.out = j.at("out").get<std::vector<float>>();
  return r;
}
}  // namespace

std::string int8_calibration_file(const std::string& checkpoint) { return checkpoint + ".int8.json"; }

std::optional<EncoderRanges> read_int8_calibration(const std::string& checkpoint) {
  std::ifstream in(int8_calibration_file(checkpoint));
  if (!in) return std::nullopt;
  const Json j = Json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", 0) != 1) return std::nullopt;
  if (j.value("checkpoint", "") != file_digest(checkpoint)) return std::nullopt;
  try {
    EncoderRanges r;
    r.own = ranges_of(j.at("own"));
    if (j.contains("mates")) r.mates = ranges_of(j.at("mates"));
    r.data = j.value("data", "");
    r.samples = j.value("samples", 0L);
    return r;
  } catch (const Json::exception&) {
    return std::nullopt;  // a damaged file: measured again, as without one
  }
}

void write_int8_calibration(const std::string& checkpoint, const EncoderRanges& r) {
  Json j{{"format", 1},
         {"checkpoint", file_digest(checkpoint)},
         {"data", r.data},
         {"samples", r.samples},
         {"own", to_json(r.own)}};
  if (r.mates) j["mates"] = to_json(*r.mates);
  write_file_atomically(int8_calibration_file(checkpoint), j.dump(1) + "\n");
}

}  // namespace hns
