#pragma once
/// \file
/// Numbers from CSV files with a header row (trajectories, simulated poses): strict, so that a
/// field like "1.5abc" or "nan" is an error naming the file, line and column, not a silent value.

#include <filesystem>
#include <string>
#include <vector>

namespace gprmap::csv {

/// `field` as a finite number, the whole field (after trimming); otherwise a FormatError
/// "`where`: column '`column`' is not a number: '`field`'".
double numberField(const std::string& field, const std::string& where, const std::string& column);

/// The named numeric columns of a CSV file whose first row names its columns (matched without
/// regard to case), one vector per name in the order asked, one value per non-blank row. Throws
/// IoError when the file cannot be read and FormatError naming the file (and line) for an empty
/// file, a missing column, a short row or a field that is not a number.
std::vector<std::vector<double>> readColumns(const std::filesystem::path& csv,
                                             const std::vector<std::string>& names);

}  // namespace gprmap::csv
