// A folder of labelled photos laid out like the Massey set: an index.csv whose header
// names its columns (path, class and person required; lighting and rep optional; others
// ignored), one photo a line, paths relative to the folder (or absolute).
#pragma once

#include <string>
#include <vector>

namespace sleight {

// A row of a photo folder's index.csv.
struct PhotoIndexRow {
  std::string path;  // joined with the folder
  std::string label, person, lighting;
  std::string rep;  // the repetition, if the index has the column ("" if not)
};

// The rows of `text`, an index.csv of the folder `data_dir` (its relative
// paths are joined with it). FileError naming `source` and the line for a header
// without path, class or person, or a row with another number of cells.
std::vector<PhotoIndexRow> ParsePhotoIndex(const std::string& text,
                                           const std::string& data_dir,
                                           const std::string& source);

// data_dir/index.csv, read and parsed; FileError naming it.
std::vector<PhotoIndexRow> ReadPhotoIndex(const std::string& data_dir);

}  // namespace sleight
