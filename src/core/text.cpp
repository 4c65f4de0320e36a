#include "gprmap/core/text.h"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace gprmap::text {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

std::string toLower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string toUpper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool isPlainName(const std::string& s) {
  return !s.empty() && s.front() != '.' && s.size() <= 200 &&
         std::none_of(s.begin(), s.end(), [](char c) {
           return c == '/' || c == '\\' || static_cast<unsigned char>(c) < 32;
         });
}

std::string printable(std::string s) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return s;
}

std::string clipped(std::string s, std::size_t max_size) {
  if (s.size() > max_size) s = s.substr(0, max_size - 3) + "...";
  return s;
}

}  // namespace gprmap::text
