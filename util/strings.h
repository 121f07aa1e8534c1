// Small parsers for option values such as "-40,0,40".
#pragma once

#include <string>
#include <vector>

namespace sleight {

// Comma-separated numbers; OptionError names `option` on a bad element.
std::vector<double> ParseNumberList(const std::string& text, const std::string& option);
std::vector<std::string> SplitString(const std::string& text, char separator);
std::string JoinStrings(const std::vector<std::string>& parts,
                        const std::string& separator);
// A number as a person writes it: 400, 0.25, 1e-06.
std::string FormatNumber(double value);

}  // namespace sleight
