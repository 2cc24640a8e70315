#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/util/numbers.h"
#include "multi_robot_guidance/util/files.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <new>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/util/yaml_checks.h"

namespace mrg {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// ---- YAML fields ----------------------------------------------------------------------------

YAML::Node requireField(const YAML::Node& root, const char* key, const std::string& src) {
  const YAML::Node field = root[key];
  if (!field || field.IsNull()) {
    throw MapLoadError(src + ": missing field '" + key + "'");
  }
  return field;
}

double numberField(const YAML::Node& field, const std::string& what, const std::string& src) {
  if (!field.IsScalar()) throw MapLoadError(src + ": '" + what + "' is not a number");
  double value = 0.0;
  try {
    value = field.as<double>();
  } catch (const YAML::Exception&) {
    throw MapLoadError(src + ": '" + what + "' is not a number (got '" + field.Scalar() + "')");
  }
  if (!std::isfinite(value)) {
    throw MapLoadError(src + ": '" + what + "' must be finite (got '" + field.Scalar() + "')");
  }
  return value;
}

// map_server reads negate as an int; YAML booleans are accepted too.
bool negateField(const YAML::Node& field, const std::string& src) {
  if (field.IsScalar()) {
    const std::string s = lower(field.Scalar());
    if (s == "0" || s == "false" || s == "no") return false;
    if (s == "1" || s == "true" || s == "yes") return true;
  }
  throw MapLoadError(src + ": 'negate' must be 0 or 1 (got '" +
                     (field.IsScalar() ? field.Scalar() : std::string("a non-scalar")) + "')");
}

// ---- Images ---------------------------------------------------------------------------------

// Pixels as read from the file, before thresholding: `channels` values per pixel, row 0 = top.
struct RawImage {
  int width = 0;
  int height = 0;
  int channels = 1;   // 1 grey, 2 grey+alpha, 3 colour, 4 colour+alpha
  bool has_alpha = false;
  int maxval = 255;   // full-scale value of one channel
  std::vector<uint16_t> pixels;
};

// The whole map YAML or image file (`kind` "map" or "image"): only a regular file (a FIFO
// would block, a device never end) of at most `max_bytes`, checked before reading.
std::string readMapFile(const std::string& path, const std::string& kind, uint64_t max_bytes) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw MapLoadError(path + ": " + kind + " file does not exist");
  if (fs::is_directory(path, ec)) throw MapLoadError(path + ": " + kind + " path is a directory");
  try {
    return mrg::readWholeFile(path, max_bytes);
  } catch (const FileReadError& e) {
    switch (e.problem) {
      case FileReadError::Problem::CannotOpen:
        throw MapLoadError(path + ": cannot open " + kind + " file for reading");
      case FileReadError::Problem::ReadFailed:
        throw MapLoadError(path + ": error while reading " + kind + " file");
      default:
        throw MapLoadError(path + ": " + kind + " file " + e.detail);
    }
  }
}

// Refuses an image of more than kMaxMapImagePixels pixels before its pixels are allocated.
void checkPixelCount(uint64_t width, uint64_t height, const std::string& path) {
  if (width * height > kMaxMapImagePixels) {
    throw MapLoadError(path + ": image of " + std::to_string(width) + " x " +
                       std::to_string(height) + " = " + std::to_string(width * height) +
                       " pixels is above the limit of " + std::to_string(kMaxMapImagePixels) +
                       " pixels");
  }
}

// Netpbm header tokens: separated by whitespace, '#' starts a comment up to the end of line.
class PnmHeader {
 public:
  PnmHeader(const std::string& bytes, const std::string& path) : bytes_(bytes), path_(path) {}
  size_t pos = 2;  // after the magic

  long number(const char* what) {
    skipSpaceAndComments();
    const size_t start = pos;
    while (pos < bytes_.size() && std::isdigit(static_cast<unsigned char>(bytes_[pos]))) ++pos;
    if (pos == start) {
      throw MapLoadError(path_ + ": bad PGM header: " + what +
                         (pos >= bytes_.size() ? " is missing (file ends)" : " is not a number"));
    }
    if (pos - start > 9) throw MapLoadError(path_ + ": bad PGM header: " + what + " is too large");
    return std::stol(bytes_.substr(start, pos - start));
  }
  // The header ends with exactly one whitespace byte before binary data.
  void endOfHeader() {
    if (pos >= bytes_.size() || !std::isspace(static_cast<unsigned char>(bytes_[pos]))) {
      throw MapLoadError(path_ + ": bad PGM header: no whitespace after maxval");
    }
    ++pos;
  }

 private:
  void skipSpaceAndComments() {
    while (pos < bytes_.size()) {
      const char c = bytes_[pos];
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos;
      } else if (c == '#') {
        while (pos < bytes_.size() && bytes_[pos] != '\n' && bytes_[pos] != '\r') ++pos;
      } else {
        break;
      }
    }
  }
  const std::string& bytes_;
  const std::string& path_;
};

RawImage readPgm(const std::string& bytes, const std::string& path) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2')) {
    throw MapLoadError(path + ": wrong magic number: not a PGM image (expected 'P5' or 'P2')");
  }
  const bool binary = bytes[1] == '5';
  PnmHeader header(bytes, path);
  const long width = header.number("width");
  const long height = header.number("height");
  const long maxval = header.number("maxval");
  if (width <= 0 || height <= 0) {
    throw MapLoadError(path + ": image has zero size (" + std::to_string(width) + " x " +
                       std::to_string(height) + ")");
  }
  if (maxval < 1 || maxval > 65535) {
    throw MapLoadError(path + ": bad PGM header: maxval " + std::to_string(maxval) +
                       " is outside 1..65535");
  }
  checkPixelCount(static_cast<uint64_t>(width), static_cast<uint64_t>(height), path);
  const size_t count = static_cast<size_t>(width) * static_cast<size_t>(height);
  RawImage img;
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  img.maxval = static_cast<int>(maxval);
  if (binary) {
    header.endOfHeader();
    const size_t bytes_per_value = maxval > 255 ? 2 : 1;
    const size_t available = bytes.size() - header.pos;
    if (available / bytes_per_value < count) {
      throw MapLoadError(path + ": truncated image data: " + std::to_string(width) + " x " +
                         std::to_string(height) + " pixels need " +
                         std::to_string(count * bytes_per_value) + " bytes, the file has " +
                         std::to_string(available));
    }
    img.pixels.resize(count);
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + header.pos);
    for (size_t i = 0; i < count; ++i) {
      // 16-bit PGM samples are big-endian (most significant byte first).
      const uint16_t v = bytes_per_value == 2
                             ? static_cast<uint16_t>((data[2 * i] << 8) | data[2 * i + 1])
                             : static_cast<uint16_t>(data[i]);
      if (v > maxval) {
        throw MapLoadError(path + ": pixel value " + std::to_string(v) + " exceeds maxval " +
                           std::to_string(maxval));
      }
      img.pixels[i] = v;
    }
  } else {
    // A P2 needs at least two bytes per value, so a small file cannot claim a huge image.
    if (count > bytes.size()) {
      throw MapLoadError(path + ": truncated image data: " + std::to_string(width) + " x " +
                         std::to_string(height) + " pixels cannot fit in " +
                         std::to_string(bytes.size()) + " bytes");
    }
    img.pixels.reserve(count);
    for (size_t i = 0; i < count; ++i) {
      long v = 0;
      try {
        v = header.number("pixel value");
      } catch (const MapLoadError&) {
        if (header.pos >= bytes.size()) {
          throw MapLoadError(path + ": truncated image data: expected " + std::to_string(count) +
                             " pixel values, found " + std::to_string(i));
        }
        throw MapLoadError(path + ": bad pixel value at position " + std::to_string(i));
      }
      if (v > maxval) {
        throw MapLoadError(path + ": pixel value " + std::to_string(v) + " exceeds maxval " +
                           std::to_string(maxval));
      }
      img.pixels.push_back(static_cast<uint16_t>(v));
    }
  }
  return img;
}

// A PNG's size from its IHDR chunk (the first, at byte 16), checked before OpenCV allocates it.
void checkPngHeader(const std::string& bytes, const std::string& path) {
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 24 || bytes.compare(0, 8, kSignature, 8) != 0 || bytes.compare(12, 4, "IHDR") != 0) {
    return;  // not a PNG (or a broken one: the decoder says so)
  }
  const auto u32 = [&](size_t at) {
    uint64_t v = 0;
    for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  checkPixelCount(u32(16), u32(20), path);
}

RawImage readWithOpenCv(const std::string& bytes, const std::string& path) {
  checkPngHeader(bytes, path);
  cv::Mat mat;
  try {
    mat = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U,
                               const_cast<char*>(bytes.data())),
                       cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw MapLoadError(path + ": cannot decode image: " + e.err);
  }
  if (mat.empty()) throw MapLoadError(path + ": cannot decode image (unsupported or corrupt file)");
  if (mat.cols <= 0 || mat.rows <= 0) throw MapLoadError(path + ": image has zero size");
  checkPixelCount(static_cast<uint64_t>(mat.cols), static_cast<uint64_t>(mat.rows), path);
  RawImage img;
  img.width = mat.cols;
  img.height = mat.rows;
  img.channels = mat.channels();
  if (img.channels < 1 || img.channels > 4) {
    throw MapLoadError(path + ": unsupported channel count " + std::to_string(img.channels));
  }
  img.has_alpha = img.channels == 2 || img.channels == 4;
  const int depth = mat.depth();
  if (depth != CV_8U && depth != CV_16U) {
    throw MapLoadError(path + ": unsupported pixel depth (only 8 and 16 bit images)");
  }
  img.maxval = depth == CV_8U ? 255 : 65535;
  img.pixels.resize(static_cast<size_t>(img.width) * img.height * img.channels);
  size_t k = 0;
  for (int r = 0; r < mat.rows; ++r) {
    for (int c = 0; c < mat.cols * img.channels; ++c) {
      img.pixels[k++] = depth == CV_8U ? mat.ptr<uint8_t>(r)[c] : mat.ptr<uint16_t>(r)[c];
    }
  }
  return img;
}

bool hasPgmName(const std::string& path) {
  const std::string ext = lower(fs::path(path).extension().string());
  return ext == ".pgm" || ext == ".pnm";
}

// A file whose name does not say PGM but whose content starts like one is parsed as PGM too, so
// truncation is always detected for PGM data.
bool looksLikePgm(const std::string& bytes) {
  return bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '5');
}

void checkMetadata(const MapMetadata& meta, const std::string& src) {
  if (!(meta.resolution > 0.0)) {
    throw MapLoadError(src + ": 'resolution' must be > 0 (got " + shortestDecimal(meta.resolution) + ")");
  }
  if (meta.occupied_thresh < 0.0 || meta.occupied_thresh > 1.0) {
    throw MapLoadError(src + ": 'occupied_thresh' must be within [0, 1] (got " +
                       shortestDecimal(meta.occupied_thresh) + ")");
  }
  if (meta.free_thresh < 0.0 || meta.free_thresh > 1.0) {
    throw MapLoadError(src + ": 'free_thresh' must be within [0, 1] (got " +
                       shortestDecimal(meta.free_thresh) + ")");
  }
  if (meta.free_thresh >= meta.occupied_thresh) {
    throw MapLoadError(src + ": 'free_thresh' (" + shortestDecimal(meta.free_thresh) +
                       ") must be below 'occupied_thresh' (" + shortestDecimal(meta.occupied_thresh) + ")");
  }
  if (meta.mode != "trinary" && meta.mode != "scale" && meta.mode != "raw") {
    throw MapLoadError(src + ": unknown 'mode' '" + meta.mode +
                       "' (expected trinary, scale or raw)");
  }
}

}  // namespace

MapMetadata loadMapMetadata(const std::string& yaml_path) {
  const std::string& src = yaml_path;
  const std::string yaml_text = readMapFile(yaml_path, "map", kMaxMapYamlBytes);

  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw MapLoadError(src + ": not valid YAML: " + e.what());
  }
  if (const std::string duplicate = duplicateYamlKeyProblem(root); !duplicate.empty()) {
    throw MapLoadError(src + ": " + duplicate);
  }
  if (!root.IsMap()) {
    throw MapLoadError(src + ": not a map description (expected a YAML mapping with image, "
                             "resolution, origin, negate, occupied_thresh, free_thresh)");
  }
  MapMetadata meta;
  const YAML::Node image = requireField(root, "image", src);
  if (!image.IsScalar() || image.Scalar().empty()) {
    throw MapLoadError(src + ": 'image' must be a file name");
  }
  meta.image = image.Scalar();
  meta.resolution = numberField(requireField(root, "resolution", src), "resolution", src);
  const YAML::Node origin = requireField(root, "origin", src);
  if (!origin.IsSequence() || origin.size() != 3) {
    throw MapLoadError(src + ": 'origin' must be a list of 3 numbers [x, y, yaw]");
  }
  meta.origin_x = numberField(origin[0], "origin[0]", src);
  meta.origin_y = numberField(origin[1], "origin[1]", src);
  meta.origin_yaw = numberField(origin[2], "origin[2]", src);
  meta.negate = negateField(requireField(root, "negate", src), src);
  meta.occupied_thresh =
      numberField(requireField(root, "occupied_thresh", src), "occupied_thresh", src);
  meta.free_thresh = numberField(requireField(root, "free_thresh", src), "free_thresh", src);
  if (const YAML::Node mode = root["mode"]; mode && !mode.IsNull()) {
    if (!mode.IsScalar()) throw MapLoadError(src + ": 'mode' must be trinary, scale or raw");
    meta.mode = mode.Scalar();
  }
  checkMetadata(meta, src);
  return meta;
}

namespace {
OccupancyGrid convertImage(const std::string& image_path, const MapMetadata& meta);
}  // namespace

OccupancyGrid loadMapImage(const std::string& image_path, const MapMetadata& meta) {
  checkMetadata(meta, image_path);
  try {
    return convertImage(image_path, meta);
  } catch (const std::bad_alloc&) {
    throw MapLoadError(image_path + ": out of memory while loading the image");
  }
}

namespace {

OccupancyGrid convertImage(const std::string& image_path, const MapMetadata& meta) {
  const std::string bytes = readMapFile(image_path, "image", kMaxMapImageBytes);
  const RawImage img = (hasPgmName(image_path) || looksLikePgm(bytes))
                           ? readPgm(bytes, image_path)
                           : readWithOpenCv(bytes, image_path);
  OccupancyGrid grid;
  grid.width = img.width;
  grid.height = img.height;
  grid.resolution = meta.resolution;
  grid.origin_x = meta.origin_x;
  grid.origin_y = meta.origin_y;
  grid.origin_yaw = meta.origin_yaw;
  grid.data.assign(static_cast<size_t>(img.width) * img.height, kCellUnknown);

  const int colour_channels = img.has_alpha ? img.channels - 1 : img.channels;
  const double maxval = img.maxval;
  const bool trinary = meta.mode == "trinary";
  const bool raw = meta.mode == "raw";
  for (int row = 0; row < img.height; ++row) {
    // Image row 0 is the top of the map; data row 0 is the bottom.
    const int y = img.height - 1 - row;
    for (int x = 0; x < img.width; ++x) {
      const size_t base = (static_cast<size_t>(row) * img.width + x) * img.channels;
      double sum = 0.0;
      for (int k = 0; k < colour_channels; ++k) sum += img.pixels[base + k];
      double value = sum / colour_channels;
      if (meta.negate) value = maxval - value;
      const bool transparent = img.has_alpha && img.pixels[base + img.channels - 1] == 0;
      int8_t cell = kCellUnknown;
      if (raw) {
        // The (negated) grey value itself; images deeper than 8 bits are scaled to 0..255.
        // Values above 127 wrap to negative, as nav_msgs' int8 data does in map_server.
        const double v8 = img.maxval <= 255 ? value : value * 255.0 / maxval;
        cell = static_cast<int8_t>(static_cast<uint8_t>(std::lround(v8)));
      } else if (transparent) {
        cell = kCellUnknown;
      } else {
        const double occ = (maxval - value) / maxval;
        if (occ > meta.occupied_thresh) {
          cell = kCellOccupied;
        } else if (occ < meta.free_thresh) {
          cell = kCellFree;
        } else if (trinary) {
          cell = kCellUnknown;
        } else {
          // In-between values keep 1..99 so that they never read as free (0) or occupied (100).
          const double ratio = (occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
          cell = static_cast<int8_t>(std::clamp<long>(std::lround(99.0 * ratio), 1, 99));
        }
      }
      grid.data[static_cast<size_t>(grid.index(x, y))] = cell;
    }
  }
  return grid;
}

}  // namespace

OccupancyGrid loadMap(const std::string& yaml_path) {
  const MapMetadata meta = loadMapMetadata(yaml_path);
  OccupancyGrid grid;
  try {
    grid = loadMapImage(mapImagePath(yaml_path, meta), meta);
  } catch (const MapLoadError& e) {
    throw MapLoadError(yaml_path + ": cannot load image '" + meta.image + "': " + e.what());
  }
  if (grid.countFree() == 0) {
    throw MapLoadError(yaml_path + ": the map has no free cell (check the image, 'negate' and "
                                   "the thresholds)");
  }
  return grid;
}

std::string mapImagePath(const std::string& yaml_path, const MapMetadata& meta) {
  fs::path image(meta.image);
  if (image.is_relative()) image = fs::path(yaml_path).parent_path() / image;
  return image.string();
}

std::string savedMapImagePath(const std::string& yaml_path) {
  const fs::path yaml(yaml_path);
  return (yaml.parent_path() / (yaml.stem().string() + ".pgm")).string();
}

void saveMap(const OccupancyGrid& grid, const std::string& yaml_path) {
  if (grid.width <= 0 || grid.height <= 0 ||
      grid.data.size() != static_cast<size_t>(grid.width) * grid.height) {
    throw MapLoadError(yaml_path + ": cannot save a grid of " + std::to_string(grid.width) + " x " +
                       std::to_string(grid.height) + " cells with " +
                       std::to_string(grid.data.size()) + " values");
  }
  if (!(grid.resolution > 0.0)) {
    throw MapLoadError(yaml_path + ": cannot save a grid with resolution " +
                       shortestDecimal(grid.resolution));
  }
  const fs::path image_path = savedMapImagePath(yaml_path);
  const std::string image_name = image_path.filename().string();

  std::string pgm = "P5\n" + std::to_string(grid.width) + " " + std::to_string(grid.height) +
                    "\n255\n";
  const size_t header_size = pgm.size();
  pgm.resize(header_size + grid.data.size());
  for (int row = 0; row < grid.height; ++row) {
    const int y = grid.height - 1 - row;
    for (int x = 0; x < grid.width; ++x) {
      const int8_t v = grid.at(x, y);
      // As map_saver: free 254, occupied 0, the rest unknown 205 (which reads back as unknown
      // with free_thresh 0.196). Intermediate values from 65 on count as occupied.
      unsigned char byte = 205;
      if (v == kCellFree) {
        byte = 254;
      } else if (v >= 65) {
        byte = 0;
      }
      pgm[header_size + static_cast<size_t>(row) * grid.width + x] = static_cast<char>(byte);
    }
  }
  std::ostringstream y;
  y << "image: " << image_name << "\n"
    << "resolution: " << shortestDecimal(grid.resolution) << "\n"
    << "origin: [" << shortestDecimal(grid.origin_x) << ", " << shortestDecimal(grid.origin_y) << ", "
    << shortestDecimal(grid.origin_yaw) << "]\n"
    << "negate: 0\n"
    << "occupied_thresh: 0.65\n"
    << "free_thresh: 0.196\n";
  try {
    writeFileAtomically(image_path.string(), pgm, true);
    writeFileAtomically(yaml_path, y.str());
  } catch (const FileError& e) {
    throw MapLoadError(yaml_path + ": cannot save map: " + e.what());
  }
}

}  // namespace mrg
