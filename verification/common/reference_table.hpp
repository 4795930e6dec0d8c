#pragma once
// The reference tables of reference/<case>/*.csv ('#' provenance lines, a header, rows), read once
// for every study that compares against them.
#include <string>
#include <vector>

namespace mpsvv {

struct ReferenceTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  // The named column as numbers; throws std::out_of_range if there is no such column.
  std::vector<double> column(const std::string& name) const;
};

// Reads reference/<relative> of the source tree; throws std::runtime_error if it is unreadable.
ReferenceTable read_reference_table(const std::string& relative);

}  // namespace mpsvv
