#pragma once
/// \file
/// Small string helpers shared by the parsers (ASCII only: file headers and commands).

#include <string>
#include <vector>

namespace gprmap::text {

/// `s` without leading and trailing blanks, tabs, carriage returns and newlines.
std::string trim(const std::string& s);
std::string toLower(std::string s);
std::string toUpper(std::string s);
/// The comma-separated fields of one CSV line, each trimmed (no quoting); a trailing comma ends
/// with an empty field.
std::vector<std::string> splitCsv(const std::string& line);
/// Whether `s` can name one file or folder inside another and nothing else: not empty, at most
/// 200 characters, no '/', '\\' or control characters, no leading '.' (so neither "." nor "..",
/// nor a hidden name).
bool isPlainName(const std::string& s);
/// `s` with each control character (a newline, a tab, ...) shown as '?', so that an error
/// message quoting it stays on one line.
std::string printable(std::string s);
/// `s` cut to at most `max_size` characters, the last three "..." where it was cut (max_size > 3).
std::string clipped(std::string s, std::size_t max_size);

}  // namespace gprmap::text
