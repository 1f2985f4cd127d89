#pragma once

// Reading ecaif's CSV result files back (RFC 4180, through Debian's libcsv): the one reader of
// every CSV file of a run folder, with typed cells that all fail the same way (CsvError naming
// the file, the line, the column, the text and what was expected).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ecaif::bench {

// A malformed or unreadable CSV file; what() names the file and the record.
class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A CSV file as text cells: the header row and the records after it.
struct CsvTable {
  // The file it came from, for messages.
  std::string source;
  std::vector<std::string> header;
  // rows[i][j]: record i (line i + 2 of a file without embedded newlines), column j.
  std::vector<std::vector<std::string>> rows;

  // Returns the index of the column named `name`; throws CsvError naming the file and the
  // column when there is none.
  std::size_t Column(const std::string& name) const;

  // Returns the index of the column named `name`, or std::nullopt when the header has none:
  // for the columns that files of older runs may lack (condition, trial, failure_cause).
  std::optional<std::size_t> OptionalColumn(const std::string& name) const;

  // True when the header has a column named `name` (files of older runs may lack one).
  bool HasColumn(const std::string& name) const;

  // "SOURCE: line N", the place of record `row` (ecaif's files hold no line break inside a
  // field, so record `row` is line row + 2: the header is line 1).
  std::string Place(std::size_t row) const;

  // Throws CsvError "SOURCE: line N: column 'NAME' is 'TEXT', expected WHAT" for cell
  // (row, column); `expected` says what the cell should have held (e.g. "0 or 1").
  [[noreturn]] void FailCell(std::size_t row, std::size_t column,
                             const std::string& expected) const;

  // The typed cells of record `row` in column `column` (an index from Column). Each reads the
  // whole cell and throws CsvError through FailCell when the text is not what it names:
  //   Text     any text, the cell as it is;
  //   Name     non-empty text ("a name");
  //   Integer  a decimal integer with an optional '-', in [min, max] ("an integer", or "an
  //            integer in [min, max]" when a bound is given);
  //   Unsigned decimal digits only that fit in 64 bits; `expected` names it in the message
  //            ("an integer >= 0" by default, e.g. "a seed (an integer >= 0)");
  //   Real     a finite decimal number ("a number");
  //   Flag     "0" or "1" (false, true).
  const std::string& Text(std::size_t row, std::size_t column) const;
  const std::string& Name(std::size_t row, std::size_t column) const;
  long long Integer(std::size_t row, std::size_t column, long long min = kNoMin,
                    long long max = kNoMax) const;
  std::uint64_t Unsigned(std::size_t row, std::size_t column,
                         const std::string& expected = "an integer >= 0") const;
  double Real(std::size_t row, std::size_t column) const;
  bool Flag(std::size_t row, std::size_t column) const;

  // Integer's bounds when none is given.
  static constexpr long long kNoMin = INT64_MIN;
  static constexpr long long kNoMax = INT64_MAX;
};

// Parses CSV `text` from a file named `source`. Every record must have as many fields as the
// header; throws CsvError ("SOURCE: record N: expected K fields, found M") otherwise, and for
// unbalanced quotes or an empty file.
CsvTable ParseCsv(const std::string& text, const std::string& source);

// Reads and parses the file at `path`; throws CsvError when it cannot be read.
CsvTable ReadCsvFile(const std::filesystem::path& path);

}  // namespace ecaif::bench
