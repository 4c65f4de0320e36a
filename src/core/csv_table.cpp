#include "gprmap/core/csv_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "gprmap/core/error.h"
#include "gprmap/core/input_file.h"
#include "gprmap/core/text.h"

namespace gprmap::csv {

double numberField(const std::string& field, const std::string& where, const std::string& column) {
  const std::string s = text::trim(field);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) {
    throw FormatError(fmt::format("{}: column '{}' is not a number: '{}'", where, column, field));
  }
  return v;
}

void forEachRow(std::istream& in, const std::string& file, std::size_t header_fields,
                const std::function<void(const std::vector<std::string>& fields,
                                         const std::string& where)>& row) {
  std::string line;
  for (std::size_t line_no = 2; std::getline(in, line); ++line_no) {
    if (text::trim(line).empty()) continue;
    const std::vector<std::string> fields = text::splitCsv(line);
    const std::string where = fmt::format("{}:{}", file, line_no);
    if (fields.size() < header_fields) {
      throw FormatError(
          fmt::format("{}: {} fields, the header has {}", where, fields.size(), header_fields));
    }
    row(fields, where);
  }
}

std::vector<std::vector<double>> readColumns(const std::filesystem::path& csv,
                                             const std::vector<std::string>& names) {
  const std::string file = csv.string();
  requireRegularFile(csv);
  std::ifstream in(csv);
  if (!in) throw IoError(fmt::format("{}: cannot open", file));
  std::string line;
  if (!std::getline(in, line)) throw FormatError(fmt::format("{}: empty file", file));
  std::vector<std::string> header = text::splitCsv(line);
  for (std::string& h : header) h = text::toLower(h);
  std::vector<std::size_t> column;
  for (const std::string& name : names) {
    const auto it = std::find(header.begin(), header.end(), text::toLower(name));
    if (it == header.end()) throw FormatError(fmt::format("{}: no column '{}'", file, name));
    column.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  std::vector<std::vector<double>> values(names.size());
  forEachRow(in, file, header.size(),
             [&](const std::vector<std::string>& fields, const std::string& where) {
               for (std::size_t k = 0; k < names.size(); ++k)
                 values[k].push_back(numberField(fields[column[k]], where, names[k]));
             });
  return values;
}

}  // namespace gprmap::csv
