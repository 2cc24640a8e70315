#include "multi_robot_guidance/topology/graph_pipeline.h"

#include <algorithm>
#include <filesystem>

#include "multi_robot_guidance/util/atomic_file.h"

namespace mrg {

std::vector<ParamField> GraphPipelineParams::fields() {
  std::vector<ParamField> all = builder.fields();
  for (const ParamField& f : preprocess.fields()) all.push_back(f);
  return all;
}

GraphPipelineResult buildGraphFromMap(const OccupancyGrid& map, const GraphPipelineParams& params,
                                      const BuildProgress& progress) {
  GraphPipelineResult result;
  result.loaded = map;
  result.preprocessed = params.preprocess.enabled();
  if (result.preprocessed) {
    result.grid = preprocessMap(map, params.preprocess, &result.preprocess_report);
    if (progress) {
      for (const std::string& line : result.preprocess_report.log) progress("preprocess: " + line);
      const PreprocessReport& r = result.preprocess_report;
      progress("preprocess: " + std::to_string(r.obstacle_specks_removed) + " obstacle specks removed, " +
               std::to_string(r.free_islands_removed) + " free islands removed, " +
               std::to_string(r.gap_cells_closed) + " gap cells closed");
    }
  } else {
    result.grid = map;
  }
  result.build = buildTopologicalGraph(result.grid, params.builder, progress);
  return result;
}

std::vector<std::pair<std::string, std::string>> encodePipelineImages(
    const GraphPipelineResult& result, const GraphPipelineParams& params, const std::string& dir,
    const StageImageOptions& options) {
  checkStageImageSize(result.grid, options, dir);
  std::vector<std::pair<std::string, std::string>> files;
  const auto add = [&](const std::string& name, const cv::Mat& image) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    files.emplace_back(path, encodePng(path, image));
  };
  if (result.preprocessed) {
    add("00_preprocessing.png", renderPreprocessing(result.loaded, params.preprocess, options));
  }
  const std::vector<std::string> names = stageImageNames();
  const std::vector<cv::Mat> images = renderStageImages(result.grid, result.build, options);
  for (size_t i = 0; i < images.size(); ++i) add(names[i], images[i]);
  return files;
}

std::vector<std::string> writePipelineImages(const GraphPipelineResult& result,
                                             const GraphPipelineParams& params,
                                             const std::string& dir,
                                             const StageImageOptions& options) {
  checkPipelineImageDir(dir);
  return replacePipelineImages(dir, encodePipelineImages(result, params, dir, options));
}

std::vector<std::string> pipelineImageNames() {
  std::vector<std::string> names = stageImageNames();
  names.insert(names.begin(), "00_preprocessing.png");
  return names;
}

void checkPipelineImageDir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status)) throw FileError(dir + ": exists and is not a folder");
  const std::vector<std::string> names = pipelineImageNames();
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (std::find(names.begin(), names.end(), name) != names.end() || parseTemporaryName(name)) continue;
    throw FileError(dir + ": holds " + name + ", which is not a stage picture; the picture folder "
                    "is replaced whole, so give one that holds only the pictures (or a new one)");
  }
  if (ec) throw FileError(dir + ": cannot list the folder: " + ec.message());
}

std::vector<std::string> replacePipelineImages(
    const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files) {
  namespace fs = std::filesystem;
  std::vector<std::string> paths;
  replaceDirectoryAtomically(dir, [&](const std::string& tmp) {
    for (const auto& [path, bytes] : files) {
      writeFileAtomically((fs::path(tmp) / fs::path(path).filename()).string(), bytes, true);
    }
  });
  for (const auto& file : files) paths.push_back((fs::path(dir) / fs::path(file.first).filename()).string());
  return paths;
}

}  // namespace mrg
