#pragma once
/// \file
/// Small string helpers shared by the parsers (ASCII only: file headers and commands).

#include <string>

namespace gprmap::text {

/// `s` without leading and trailing blanks, tabs, carriage returns and newlines.
std::string trim(const std::string& s);
std::string toLower(std::string s);
std::string toUpper(std::string s);

}  // namespace gprmap::text
