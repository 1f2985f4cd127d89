#pragma once

// Reading ecaif's CSV result files back (RFC 4180, through Debian's libcsv).

#include <filesystem>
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
};

// Parses CSV `text` from a file named `source`. Every record must have as many fields as the
// header; throws CsvError ("SOURCE: record N: expected K fields, found M") otherwise, and for
// unbalanced quotes or an empty file.
CsvTable ParseCsv(const std::string& text, const std::string& source);

// Reads and parses the file at `path`; throws CsvError when it cannot be read.
CsvTable ReadCsvFile(const std::filesystem::path& path);

}  // namespace ecaif::bench
