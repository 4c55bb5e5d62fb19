#include "core/common/csv.h"

#include <cassert>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace apfplan {

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0.0) return "0";  // also for -0
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", value);
  return buf;
}

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(columns.size()) {
  for (const std::string& name : columns) add(std::string_view(name));
  text_ += '\n';
  cells_in_row_ = 0;
}

void CsvTable::separator() {
  if (cells_in_row_++ > 0) text_ += ',';
}

CsvTable& CsvTable::add(double value) {
  separator();
  text_ += format_number(value);
  return *this;
}

CsvTable& CsvTable::add(long long value) {
  separator();
  text_ += std::to_string(value);
  return *this;
}

CsvTable& CsvTable::add(std::string_view text) {
  separator();
  if (text.find_first_of(",\"\n") == std::string_view::npos) {
    text_ += text;
    return *this;
  }
  text_ += '"';
  for (const char c : text) {
    if (c == '"') text_ += '"';
    text_ += c;
  }
  text_ += '"';
  return *this;
}

void CsvTable::end_row() {
  if (cells_in_row_ != columns_) {
    throw std::logic_error("CsvTable: row has " + std::to_string(cells_in_row_) + " cells, header " +
                           std::to_string(columns_));
  }
  text_ += '\n';
  cells_in_row_ = 0;
  ++rows_;
}

int CsvData::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<double> CsvData::numbers(std::string_view name) const {
  const int c = column(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& row : rows) {
    double v = std::numeric_limits<double>::quiet_NaN();
    if (c >= 0 && static_cast<std::size_t>(c) < row.size()) {
      const std::string& cell = row[static_cast<std::size_t>(c)];
      if (cell == "inf") {
        v = std::numeric_limits<double>::infinity();
      } else if (cell == "-inf") {
        v = -std::numeric_limits<double>::infinity();
      } else if (!cell.empty() && cell != "nan") {
        double parsed = 0.0;
        const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), parsed);
        if (ec == std::errc() && ptr == cell.data() + cell.size()) v = parsed;
      }
    }
    out.push_back(v);
  }
  return out;
}

CsvData parse_csv(std::string_view text) {
  CsvData data;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, first = true;
  auto end_row = [&] {
    row.push_back(cell);
    cell.clear();
    if (first) {
      data.header = std::move(row);
      first = false;
    } else if (!(row.size() == 1 && row[0].empty())) {
      data.rows.push_back(std::move(row));
    }
    row.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(cell);
      cell.clear();
    } else if (c == '\n') {
      end_row();
    } else if (c != '\r') {
      cell += c;
    }
  }
  if (!cell.empty() || !row.empty()) end_row();
  return data;
}

}  // namespace apfplan
