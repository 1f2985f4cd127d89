#include "scenarios/observation_model.h"

#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "common/file.h"
#include "scenarios/scenario_yaml.h"

namespace ecaif::scenarios {
namespace {

using internal::Context;
using internal::Fail;

constexpr const char* kNone = "none";

// the file's columns: the grid's labels in grid order, then none
std::vector<std::string> Columns(const Grid& grid) {
  std::vector<std::string> columns;
  for (std::size_t p = 0; p < grid.points.size(); ++p) {
    columns.push_back(PointLabel(grid, static_cast<int>(p)));
  }
  columns.emplace_back(kNone);
  return columns;
}

void CheckRow(const Context& ctx, const YAML::Node& node, const std::string& path, std::size_t size,
              std::size_t found) {
  if (found != size) {
    Fail(ctx, node,
         "expected " + std::to_string(size) + " entries (one per column) for " + path + ", found " +
             std::to_string(found));
  }
}

// the file's keys, its format, and the fields the fit records (description, pseudo_count,
// prior_count): the model without its rows
ObservationModel ReadHeader(const Context& ctx, const YAML::Node& root) {
  internal::CheckMap(ctx, root, "the observation model",
                     {"format", "description", "pseudo_count", "prior_count", "columns", "rows"});
  for (const char* key : {"format", "columns", "rows"}) {
    if (!root[key]) {
      Fail(ctx, root,
           std::string("expected key '") + key + "' in the observation model, found none");
    }
  }
  const std::string format = internal::ReadString(ctx, root["format"], "format");
  if (format != kObservationModelFormat) {
    Fail(ctx, root["format"],
         "expected format " + std::string(kObservationModelFormat) + ", found '" + format + "'");
  }
  ObservationModel model;
  if (root["description"]) {
    model.description = internal::ReadString(ctx, root["description"], "description");
  }
  for (const auto& [key, member] :
       {std::pair<const char*, double*>{"pseudo_count", &model.pseudo_count},
        std::pair<const char*, double*>{"prior_count", &model.prior_count}}) {
    if (!root[key]) continue;
    *member = internal::ReadDoubleIn(ctx, root[key], key, 0.0, false, 1e300, false);
  }
  return model;
}

// checks that `columns` is `want`: the grid's labels in grid order, then none
void CheckColumns(const Context& ctx, const YAML::Node& columns, const Grid& grid,
                  const std::vector<std::string>& want) {
  if (!columns.IsSequence() || columns.size() != want.size()) {
    Fail(ctx, columns,
         "expected columns, the scenario's " + std::to_string(grid.points.size()) +
             " grid points in grid order then none (" + internal::Join(want) + "), found " +
             internal::Found(columns));
  }
  for (std::size_t i = 0; i < want.size(); ++i) {
    const std::string name = internal::ReadString(ctx, columns[i], "columns");
    const bool ok =
        i + 1 == want.size() ? name == kNone : FindPoint(grid, name) == static_cast<int>(i);
    if (!ok) {
      Fail(ctx, columns[i],
           "expected column " + std::to_string(i + 1) + " to be " + want[i] + ", found '" + name +
               "'");
    }
  }
}

// the probabilities of the row at `row_path` (a map with p and maybe counts): one per column
// (`want`), each in (0, 1], summing to 1 within 1e-6
std::vector<double> ReadRowProbabilities(const Context& ctx, const YAML::Node& row,
                                         const std::string& row_path,
                                         const std::vector<std::string>& want) {
  internal::CheckMap(ctx, row, row_path, {"counts", "p"});
  const YAML::Node probabilities = row["p"];
  if (!probabilities) {
    Fail(ctx, row, "expected key 'p' in " + row_path + ", found none");
  }
  std::vector<double> values = internal::ReadNumbers(ctx, probabilities, row_path + ".p");
  CheckRow(ctx, probabilities, row_path + ".p", want.size(), values.size());
  double sum = 0.0;
  for (std::size_t q = 0; q < values.size(); ++q) {
    if (!(values[q] > 0.0 && values[q] <= 1.0)) {
      Fail(ctx, probabilities[q],
           "expected a probability in (0, 1] for " + row_path + ".p (column " + want[q] +
               "; an observation a model gives probability 0 breaks inference), found " +
               internal::FormatDouble(values[q]));
    }
    sum += values[q];
  }
  if (std::abs(sum - 1.0) > 1e-6) {
    Fail(ctx, probabilities,
         "expected the probabilities of " + row_path + ".p to sum to 1 (within 1e-6), found " +
             internal::FormatDouble(sum));
  }
  return values;
}

// the counts `c` of the row at `row_path`: `size` non-negative integers
std::vector<std::int64_t> ReadRowCounts(const Context& ctx, const YAML::Node& c,
                                        const std::string& row_path, std::size_t size) {
  if (!c.IsSequence()) {
    Fail(ctx, c,
         "expected a list of counts for " + row_path + ".counts, found " + internal::Found(c));
  }
  CheckRow(ctx, c, row_path + ".counts", size, c.size());
  std::vector<std::int64_t> counts;
  for (std::size_t q = 0; q < c.size(); ++q) {
    std::int64_t n = 0;
    if (!c[q].IsScalar() || c[q].Scalar().rfind('-', 0) == 0 ||
        !YAML::convert<std::int64_t>::decode(c[q], n)) {
      Fail(ctx, c[q],
           "expected a non-negative integer count for " + row_path + ".counts, found " +
               internal::Found(c[q]));
    }
    counts.push_back(n);
  }
  return counts;
}

// the rows into model->probabilities (and model->counts when the rows have them): one row per
// grid point, each with counts when one has them
void ReadRows(const Context& ctx, const YAML::Node& rows, const Grid& grid,
              const std::vector<std::string>& want, ObservationModel* model) {
  if (!rows.IsMap()) {
    Fail(ctx, rows,
         "expected a map from grid points to rows for rows, found " + internal::Found(rows));
  }
  const std::size_t k = grid.points.size();
  model->probabilities.assign(k, {});
  std::vector<std::vector<std::int64_t>> counts(k);
  std::set<int> seen;
  bool any_counts = false;
  for (const auto& item : rows) {
    const std::string name = internal::ReadString(ctx, item.first, "rows");
    const int p = FindPoint(grid, name);
    if (p < 0) {
      Fail(ctx, item.first, "expected a grid point of the scenario in rows, found '" + name + "'");
    }
    if (!seen.insert(p).second) {
      Fail(ctx, item.first, "expected each grid point once in rows, found " + name + " twice");
    }
    const std::string row_path = "rows." + name;
    model->probabilities[static_cast<std::size_t>(p)] =
        ReadRowProbabilities(ctx, item.second, row_path, want);
    if (const YAML::Node c = item.second["counts"]) {
      any_counts = true;
      counts[static_cast<std::size_t>(p)] = ReadRowCounts(ctx, c, row_path, k + 1);
    }
  }
  for (std::size_t p = 0; p < k; ++p) {
    if (model->probabilities[p].empty()) {
      Fail(ctx, rows, "expected a row for every grid point in rows, found none for " + want[p]);
    }
  }
  if (any_counts) {
    for (std::size_t p = 0; p < k; ++p) {
      if (counts[p].empty()) {
        Fail(ctx, rows,
             "expected counts in every row when one has them, found none for " + want[p]);
      }
    }
    model->counts = std::move(counts);
  }
}

}  // namespace

ObservationModel FitObservationModel(const std::vector<std::vector<std::int64_t>>& counts,
                                     double pseudo_count, double prior_count,
                                     const std::string& description) {
  if (!(std::isfinite(pseudo_count) && pseudo_count > 0.0) ||
      !(std::isfinite(prior_count) && prior_count >= 0.0)) {
    throw std::invalid_argument(
        "FitObservationModel: expected pseudo_count > 0 and prior_count >= 0, both finite");
  }
  const std::size_t k = counts.size();
  ObservationModel model;
  model.description = description;
  model.pseudo_count = pseudo_count;
  model.prior_count = prior_count;
  model.counts = counts;
  for (std::size_t p = 0; p < k; ++p) {
    if (counts[p].size() != k + 1) {
      throw std::invalid_argument("FitObservationModel: expected " + std::to_string(k + 1) +
                                  " counts in row " + std::to_string(p) + ", found " +
                                  std::to_string(counts[p].size()));
    }
    double total = 0.0;
    for (const std::int64_t n : counts[p]) {
      if (n < 0) throw std::invalid_argument("FitObservationModel: a count is negative");
      total += static_cast<double>(n);
    }
    const double denominator = total + static_cast<double>(k + 1) * pseudo_count + prior_count;
    std::vector<double> row(k + 1);
    for (std::size_t q = 0; q <= k; ++q) {
      row[q] = (static_cast<double>(counts[p][q]) + pseudo_count + (q == p ? prior_count : 0.0)) /
               denominator;
    }
    model.probabilities.push_back(std::move(row));
  }
  return model;
}

std::string SaveObservationModel(const ObservationModel& model, const Grid& grid) {
  const std::vector<std::string> columns = Columns(grid);
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << std::string(kObservationModelFormat);
  out << YAML::Key << "description" << YAML::Value << model.description;
  out << YAML::Key << "pseudo_count" << YAML::Value << internal::FormatDouble(model.pseudo_count);
  out << YAML::Key << "prior_count" << YAML::Value << internal::FormatDouble(model.prior_count);
  out << YAML::Key << "columns" << YAML::Value << YAML::Flow << columns;
  out << YAML::Key << "rows" << YAML::Value << YAML::BeginMap;
  for (std::size_t p = 0; p < model.probabilities.size(); ++p) {
    out << YAML::Key << columns[p] << YAML::Value << YAML::Flow << YAML::BeginMap;
    if (p < model.counts.size()) {
      out << YAML::Key << "counts" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const std::int64_t n : model.counts[p]) out << n;
      out << YAML::EndSeq;
    }
    out << YAML::Key << "p" << YAML::Value;
    internal::EmitNumbers(out, model.probabilities[p].data(), model.probabilities[p].size());
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

ObservationModel LoadObservationModel(const std::string& path, const Grid& grid) {
  Context ctx;
  ctx.label = path;
  const std::optional<std::string> text = common::ReadWholeFile(path);
  if (!text) {
    internal::FailAt(ctx, YAML::Mark(), "expected a readable observation model file, found none");
  }
  const YAML::Node root = internal::LoadYaml(ctx, *text);
  ObservationModel model = ReadHeader(ctx, root);
  const std::vector<std::string> want = Columns(grid);
  CheckColumns(ctx, root["columns"], grid, want);
  ReadRows(ctx, root["rows"], grid, want, &model);
  return model;
}

std::vector<std::vector<double>> ReportedPointMatrix(const ObservationModel& model) {
  std::vector<std::vector<double>> matrix;
  for (const std::vector<double>& row : model.probabilities) {
    const std::size_t k = row.size() - 1;
    double seen = 0.0;
    for (std::size_t q = 0; q < k; ++q) seen += row[q];
    std::vector<double> out(k);
    for (std::size_t q = 0; q < k; ++q) out[q] = row[q] / seen;
    matrix.push_back(std::move(out));
  }
  return matrix;
}

}  // namespace ecaif::scenarios
