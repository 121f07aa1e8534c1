#include "eval/photo_index.h"

#include <algorithm>
#include <filesystem>

#include "util/atomic_file.h"
#include "util/error.h"
#include "util/strings.h"

namespace sleight {
namespace fs = std::filesystem;

std::vector<PhotoIndexRow> ParsePhotoIndex(const std::string& text,
                                           const std::string& data_dir,
                                           const std::string& source) {
  std::vector<PhotoIndexRow> rows;
  std::vector<std::string> header;
  int line_number = 0;
  for (const std::string& line : SplitString(text, '\n')) {
    ++line_number;
    std::string clean = line;
    if (!clean.empty() && clean.back() == '\r') clean.pop_back();
    if (clean.empty()) continue;
    const std::vector<std::string> cells = SplitString(clean, ',');
    if (header.empty()) {
      header = cells;
      for (const char* need : {"path", "class", "person"})
        if (std::find(header.begin(), header.end(), need) == header.end())
          throw FileError(source, "line " + std::to_string(line_number) +
                                      ": no column '" + need + "'");
      continue;
    }
    if (cells.size() != header.size())
      throw FileError(source, "line " + std::to_string(line_number) + ": expected " +
                                  std::to_string(header.size()) + " columns");
    PhotoIndexRow row;
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == "path")
        row.path = (fs::path(data_dir) / cells[i]).string();
      else if (header[i] == "class")
        row.label = cells[i];
      else if (header[i] == "person")
        row.person = cells[i];
      else if (header[i] == "lighting")
        row.lighting = cells[i];
      else if (header[i] == "rep")
        row.rep = cells[i];
    }
    rows.push_back(row);
  }
  return rows;
}

std::vector<PhotoIndexRow> ReadPhotoIndex(const std::string& data_dir) {
  const std::string path = (fs::path(data_dir) / "index.csv").string();
  return ParsePhotoIndex(ReadFileBytes(path), data_dir, path);
}

}  // namespace sleight
