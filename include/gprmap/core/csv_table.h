#pragma once
/// \file
/// Numbers from CSV files with a header row (trajectories, simulated poses): strict, so that a
/// field like "1.5abc" or "nan" is an error naming the file, line and column, not a silent value.

#include <filesystem>
#include <functional>
#include <istream>
#include <string>
#include <vector>

namespace gprmap::csv {

/// `field` as a finite number, the whole field (after trimming); otherwise a FormatError
/// "`where`: column '`column`' is not a number: '`field`'".
double numberField(const std::string& field, const std::string& where, const std::string& column);

/// Calls `row(fields, where)` for every non-blank line left in `in` after its header row (so the
/// first is line 2 of `file`), with the line's trimmed fields and "`file`:`line`" for messages.
/// Throws FormatError "`where`: N fields, the header has M" for a row shorter than the header.
void forEachRow(std::istream& in, const std::string& file, std::size_t header_fields,
                const std::function<void(const std::vector<std::string>& fields,
                                         const std::string& where)>& row);

/// The named numeric columns of a CSV file whose first row names its columns (matched without
/// regard to case), one vector per name in the order asked, one value per non-blank row. Throws
/// IoError when the file cannot be read and FormatError naming the file (and line) for an empty
/// file, a missing column, a short row or a field that is not a number.
std::vector<std::vector<double>> readColumns(const std::filesystem::path& csv,
                                             const std::vector<std::string>& names);

}  // namespace gprmap::csv
