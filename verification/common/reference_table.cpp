#include "reference_table.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "result.hpp"

namespace mpsvv {

std::vector<double> ReferenceTable::column(const std::string& name) const {
  const auto at = std::find(columns.begin(), columns.end(), name);
  if (at == columns.end()) throw std::out_of_range("reference table: no column '" + name + "'");
  const auto k = static_cast<std::size_t>(at - columns.begin());
  std::vector<double> v;
  for (const auto& r : rows) v.push_back(std::stod(r.at(k)));
  return v;
}

ReferenceTable read_reference_table(const std::string& relative) {
  const auto path = source_dir() / "reference" / relative;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  ReferenceTable t;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
    if (t.columns.empty()) t.columns = fields;
    else t.rows.push_back(fields);
  }
  return t;
}

}  // namespace mpsvv
