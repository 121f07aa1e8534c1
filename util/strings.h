// Small parsers for option values such as "-40,0,40".
#pragma once

#include <string>
#include <vector>

namespace sleight {

// Comma-separated numbers; OptionError names `option` on a bad element.
std::vector<double> ParseNumberList(const std::string& text, const std::string& option);
std::vector<std::string> SplitString(const std::string& text, char separator);

}  // namespace sleight
