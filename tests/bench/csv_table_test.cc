// The one reader of a run folder's CSV files: its typed cells and their single error shape.

#include "bench/output/csv_table.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>

namespace ecaif::bench {
namespace {

// Returns what() of the CsvError `read` throws, or "" when it throws none.
template <typename Read>
std::string ErrorOf(Read read) {
  try {
    read();
  } catch (const CsvError& e) {
    return e.what();
  }
  return "";
}

const CsvTable kTable = ParseCsv(
    "name,count,rate,flag,seed\n"
    "a,3,0.25,1,18446744073709551615\n"
    ",-2,1e-320,0,007\n"
    "b,x,nan,2,-1\n"
    "c,99999999999999999999,1e999,,1.5\n",
    "runs/episodes.csv");

TEST(CsvTableTest, TypedCellsReadWhatTheyName) {
  EXPECT_EQ(kTable.Name(0, 0), "a");
  EXPECT_EQ(kTable.Integer(0, 1), 3);
  EXPECT_EQ(kTable.Integer(1, 1), -2);
  EXPECT_DOUBLE_EQ(kTable.Real(0, 2), 0.25);
  EXPECT_NEAR(kTable.Real(1, 2), 0.0, 1e-300);  // an underflow reads as about 0
  EXPECT_TRUE(kTable.Flag(0, 3));
  EXPECT_FALSE(kTable.Flag(1, 3));
  EXPECT_EQ(kTable.Unsigned(0, 4), 18446744073709551615ULL);
  EXPECT_EQ(kTable.Unsigned(1, 4), 7U);
  EXPECT_EQ(kTable.Text(1, 0), "");
  EXPECT_TRUE(kTable.HasColumn("seed"));
  EXPECT_FALSE(kTable.HasColumn("trial"));
}

TEST(CsvTableTest, AnOptionalColumnIsItsIndexOrNoneWhereColumnWouldThrow) {
  EXPECT_EQ(kTable.OptionalColumn("name"), std::optional<std::size_t>(0));
  EXPECT_EQ(kTable.OptionalColumn("seed"), std::optional<std::size_t>(4));
  EXPECT_EQ(kTable.OptionalColumn("seed"), kTable.Column("seed"));
  EXPECT_EQ(kTable.OptionalColumn("trial"), std::nullopt);
  EXPECT_EQ(kTable.OptionalColumn("Seed"), std::nullopt);  // names are case-sensitive
  EXPECT_EQ(ErrorOf([] { kTable.Column("trial"); }),
            "runs/episodes.csv: no column 'trial' in the header");
  // a repeated name is found at its first column, by both
  const CsvTable twice = ParseCsv("a,b,a\n1,2,3\n", "twice.csv");
  EXPECT_EQ(twice.OptionalColumn("a"), std::optional<std::size_t>(0));
  EXPECT_EQ(twice.Column("a"), 0U);
  EXPECT_EQ(ParseCsv("a\n", "one.csv").OptionalColumn("b"), std::nullopt);
}

TEST(CsvTableTest, EveryBadCellFailsNamingFileLineColumnTextAndWhatWasExpected) {
  const std::string at = "runs/episodes.csv: line ";
  EXPECT_EQ(ErrorOf([] { kTable.Name(1, 0); }), at + "3: column 'name' is '', expected a name");
  EXPECT_EQ(ErrorOf([] { kTable.Integer(2, 1); }),
            at + "4: column 'count' is 'x', expected an integer");
  EXPECT_EQ(ErrorOf([] { kTable.Integer(3, 1); }),
            at + "5: column 'count' is '99999999999999999999', expected an integer");
  EXPECT_EQ(ErrorOf([] { kTable.Integer(1, 1, 0, 10); }),
            at + "3: column 'count' is '-2', expected an integer in [0, 10]");
  EXPECT_EQ(ErrorOf([] { kTable.Real(2, 2); }),
            at + "4: column 'rate' is 'nan', expected a number");
  EXPECT_EQ(ErrorOf([] { kTable.Real(3, 2); }),
            at + "5: column 'rate' is '1e999', expected a number");
  EXPECT_EQ(ErrorOf([] { kTable.Flag(2, 3); }), at + "4: column 'flag' is '2', expected 0 or 1");
  EXPECT_EQ(ErrorOf([] { kTable.Flag(3, 3); }), at + "5: column 'flag' is '', expected 0 or 1");
  EXPECT_EQ(ErrorOf([] { kTable.Unsigned(2, 4, "a seed"); }),
            at + "4: column 'seed' is '-1', expected a seed");
  EXPECT_EQ(ErrorOf([] { kTable.Unsigned(3, 4); }),
            at + "5: column 'seed' is '1.5', expected an integer >= 0");
  EXPECT_EQ(ErrorOf([] { kTable.Column("trial"); }),
            "runs/episodes.csv: no column 'trial' in the header");
}

}  // namespace
}  // namespace ecaif::bench
