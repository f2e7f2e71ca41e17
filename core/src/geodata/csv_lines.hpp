#pragma once
// Where a CSV's records start, as a spreadsheet user counts lines (the
// header is line 1): GDAL numbers a CSV's features 1, 2, ... skipping
// empty lines, and a quoted cell may hold line breaks, so that feature 7
// is not always line 8. For the errors of the obstacle reader (not part of
// the library's interface).
#include <cstddef>
#include <string>
#include <vector>

namespace uavplan::geodata {

/// The line (1-based) on which each data record of the CSV at `path`
/// starts, the first record after the header at [0]: GDAL's feature FID k
/// is at [k - 1]. At most `max_records`; empty if the file cannot be read.
std::vector<std::size_t> csv_record_lines(const std::string& path, std::size_t max_records);

}  // namespace uavplan::geodata
