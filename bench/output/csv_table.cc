#include "bench/output/csv_table.h"

#include <csv.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

#include "common/file.h"

namespace ecaif::bench {
namespace {

// The parser's accumulating state, handed to libcsv's callbacks.
struct Collector {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> current;
};

void OnField(void* data, std::size_t size, void* collector) {
  static_cast<Collector*>(collector)->current.emplace_back(static_cast<const char*>(data), size);
}

void OnRecord(int /*terminator*/, void* collector) {
  auto* c = static_cast<Collector*>(collector);
  c->records.push_back(std::move(c->current));
  c->current.clear();
}

}  // namespace

std::size_t CsvTable::Column(const std::string& name) const {
  const std::optional<std::size_t> column = OptionalColumn(name);
  if (!column) throw CsvError(source + ": no column '" + name + "' in the header");
  return *column;
}

std::optional<std::size_t> CsvTable::OptionalColumn(const std::string& name) const {
  const auto found = std::find(header.begin(), header.end(), name);
  if (found == header.end()) return std::nullopt;
  return static_cast<std::size_t>(found - header.begin());
}

bool CsvTable::HasColumn(const std::string& name) const { return OptionalColumn(name).has_value(); }

std::string CsvTable::Place(std::size_t row) const {
  return source + ": line " + std::to_string(row + 2);
}

void CsvTable::FailCell(std::size_t row, std::size_t column, const std::string& expected) const {
  throw CsvError(Place(row) + ": column '" + header[column] + "' is '" + rows[row][column] +
                 "', expected " + expected);
}

const std::string& CsvTable::Text(std::size_t row, std::size_t column) const {
  return rows[row][column];
}

const std::string& CsvTable::Name(std::size_t row, std::size_t column) const {
  const std::string& text = rows[row][column];
  if (text.empty()) FailCell(row, column, "a name");
  return text;
}

long long CsvTable::Integer(std::size_t row, std::size_t column, long long min,
                            long long max) const {
  const std::string& text = rows[row][column];
  const bool bounded = min != kNoMin || max != kNoMax;
  const std::string expected =
      bounded ? "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]"
              : std::string("an integer");
  const bool digits =
      !text.empty() && std::all_of(text.begin() + (text[0] == '-' ? 1 : 0), text.end(),
                                   [](char ch) { return ch >= '0' && ch <= '9'; });
  if (!digits || text == "-") FailCell(row, column, expected);
  errno = 0;
  const long long value = std::strtoll(text.c_str(), nullptr, 10);
  if (errno != 0 || value < min || value > max) FailCell(row, column, expected);
  return value;
}

std::uint64_t CsvTable::Unsigned(std::size_t row, std::size_t column,
                                 const std::string& expected) const {
  const std::string& text = rows[row][column];
  const bool digits = !text.empty() && std::all_of(text.begin(), text.end(),
                                                   [](char ch) { return ch >= '0' && ch <= '9'; });
  if (!digits) FailCell(row, column, expected);
  errno = 0;
  const unsigned long long value = std::strtoull(text.c_str(), nullptr, 10);
  if (errno != 0) FailCell(row, column, expected);
  return value;
}

double CsvTable::Real(std::size_t row, std::size_t column) const {
  const std::string& text = rows[row][column];
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);  // an underflow reads as about 0
  if (text.empty() || *end != '\0' || !std::isfinite(value)) {
    FailCell(row, column, "a number");
  }
  return value;
}

bool CsvTable::Flag(std::size_t row, std::size_t column) const {
  const std::string& text = rows[row][column];
  if (text != "0" && text != "1") FailCell(row, column, "0 or 1");
  return text == "1";
}

CsvTable ParseCsv(const std::string& text, const std::string& source) {
  csv_parser parser{};
  if (csv_init(&parser, CSV_STRICT | CSV_STRICT_FINI | CSV_APPEND_NULL) != 0) {
    throw CsvError(source + ": cannot start the CSV parser");
  }
  Collector collector;
  const std::size_t parsed =
      csv_parse(&parser, text.data(), text.size(), OnField, OnRecord, &collector);
  const bool bad = parsed != text.size() || csv_fini(&parser, OnField, OnRecord, &collector) != 0;
  const std::string reason = bad ? csv_strerror(csv_error(&parser)) : "";
  csv_free(&parser);
  if (bad) {
    throw CsvError(source + ": record " + std::to_string(collector.records.size() + 1) +
                   ": not valid CSV (" + reason + ")");
  }
  if (collector.records.empty()) throw CsvError(source + ": empty, expected a header row");

  CsvTable table;
  table.source = source;
  table.header = std::move(collector.records.front());
  for (std::size_t r = 1; r < collector.records.size(); ++r) {
    if (collector.records[r].size() != table.header.size()) {
      throw CsvError(source + ": record " + std::to_string(r + 1) + ": expected " +
                     std::to_string(table.header.size()) + " fields, found " +
                     std::to_string(collector.records[r].size()));
    }
    table.rows.push_back(std::move(collector.records[r]));
  }
  return table;
}

CsvTable ReadCsvFile(const std::filesystem::path& path) {
  const std::optional<std::string> text = common::ReadWholeFile(path);
  if (!text) throw CsvError(path.string() + ": cannot be read (missing or not permitted)");
  return ParseCsv(*text, path.string());
}

}  // namespace ecaif::bench
