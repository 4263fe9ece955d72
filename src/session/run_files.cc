#include "sges/session/run_files.h"

#include <filesystem>

namespace sges {

RunFiles RunFiles::ForRun(const std::string& out) {
  const std::string ext = ".csv";
  RunFiles p;
  if (out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0) {
    const std::string stem = out.substr(0, out.size() - ext.size());
    p.rows = out;
    p.config = stem + ".config.json";
    p.checkpoint = stem + ".ckpt";
    return p;
  }
  std::string dir = out;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  p.directory = dir;
  p.rows = dir + "/history.csv";
  p.config = dir + "/config.json";
  p.checkpoint = dir + "/checkpoint.ckpt";
  return p;
}

RunFiles RunFiles::InDirectory(const std::string& dir, const std::string& rows_name,
                               const std::vector<std::string>& others) {
  const std::filesystem::path d(dir);
  RunFiles p;
  p.directory = dir;
  p.rows = (d / rows_name).string();
  p.config = (d / "config.json").string();
  p.checkpoint = (d / "checkpoint.ckpt").string();
  for (const std::string& name : others) p.others.push_back((d / name).string());
  return p;
}

}  // namespace sges
