#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace apfplan {

/// Builds a CSV table in memory (header first, then rows); written whole with
/// write_file_atomic. Numbers are printed with %.10g (non-finite as "nan", "inf", "-inf"), so
/// the same value always prints the same way.
class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> columns);

  CsvTable& add(double value);
  CsvTable& add(long long value);
  CsvTable& add(int value) { return add(static_cast<long long>(value)); }
  CsvTable& add(std::string_view text);  ///< quoted when it holds a comma, quote or newline
  CsvTable& add(const char* text) { return add(std::string_view(text)); }
  /// Ends the current row; the number of cells must match the header.
  void end_row();

  const std::string& text() const { return text_; }
  std::size_t rows() const { return rows_; }
  std::size_t columns() const { return columns_; }

 private:
  void separator();
  std::string text_;
  std::size_t columns_ = 0, cells_in_row_ = 0, rows_ = 0;
};

/// Formats a number as CsvTable does.
std::string format_number(double value);

/// A parsed CSV file: header and rows of cells (no quoting support beyond what CsvTable
/// writes). For reading back run outputs.
struct CsvData {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// Column index by name, -1 if absent.
  int column(std::string_view name) const;
  /// The column as numbers (NaN for empty or unparsable cells).
  std::vector<double> numbers(std::string_view name) const;
};

CsvData parse_csv(std::string_view text);

}  // namespace apfplan
