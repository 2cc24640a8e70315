// libFuzzer target: the map loader (map/map_loader.h), YAML and image in one input: the bytes
// before the first kImageSeparator are the map YAML, those after it the image (empty when there
// is no separator). Both are written to regular files in a scratch folder per run. When the
// YAML names its image by a plain file name, the image bytes are written under that name and
// the whole loadMap runs; otherwise (a path, an unusual name) loadMapMetadata and loadMapImage
// run on a file of the image bytes named like the YAML's image (by its extension), so that the
// fuzzer never writes outside the scratch folder. Every input is refused with MapLoadError or
// gives a grid of the image's size.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "fuzz_files.h"
#include "multi_robot_guidance/map/map_loader.h"

namespace {

const std::string kImageSeparator = "\n#%IMAGE%#\n";

bool plainFileName(const std::string& name) {
  if (name.empty() || name.size() > 64 || name == "." || name == ".." || name == "map.yaml") return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

void checkGrid(const mrg::OccupancyGrid& grid) {
  if (grid.width <= 0 || grid.height <= 0 ||
      grid.data.size() != static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height)) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const size_t cut = input.find(kImageSeparator);
  const std::string yaml = input.substr(0, cut);
  const std::string image = cut == std::string::npos ? "" : input.substr(cut + kImageSeparator.size());
  const auto* image_bytes = reinterpret_cast<const uint8_t*>(image.data());
  const std::string yaml_path =
      mrg_fuzz::writeScratchFile("map.yaml", reinterpret_cast<const uint8_t*>(yaml.data()), yaml.size());
  mrg::MapMetadata meta;
  try {
    meta = mrg::loadMapMetadata(yaml_path);
  } catch (const mrg::MapLoadError&) {
    return 0;
  }
  std::string image_path;
  try {
    if (plainFileName(meta.image)) {
      image_path = mrg_fuzz::writeScratchFile(meta.image, image_bytes, image.size());
      checkGrid(mrg::loadMap(yaml_path));
    } else {
      std::string extension = std::filesystem::path(meta.image).extension().string();
      if (!plainFileName(extension)) extension.clear();
      image_path = mrg_fuzz::writeScratchFile("image" + extension, image_bytes, image.size());
      checkGrid(mrg::loadMapImage(image_path, meta));
    }
  } catch (const mrg::MapLoadError&) {
  }
  std::error_code ec;
  std::filesystem::remove(image_path, ec);
  return 0;
}
