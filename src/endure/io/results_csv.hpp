// runs.csv: one row per run (index, configuration, iterations, seed, policy, overrides,
// scenario_hash, version, world_hash, then one column per swept scenario key with its plain
// value, then every metric), written whole (reproduce, collate) or streamed one fsynced row at a
// time (sweep), and read back for resume and collate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "endure/metrics/run_metrics.hpp"

namespace endure {

/// The identity columns that start every runs.csv row, in order. Together with the binary
/// named by `version` they reproduce the run: `endure run --set <overrides...> --seed S
/// --iterations N` on the same base scenario gives the same scenario_hash and world_hash.
inline const std::vector<std::string> kRunIdentityColumns = {
    "index",     "configuration", "iterations", "seed",      "policy",
    "overrides", "scenario_hash", "version",    "world_hash"};

/// Separator of the assignments in the `overrides` column.
inline constexpr char kOverrideSeparator = ';';

/// A CSV table: a header and rows of raw (unquoted) fields.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// Index of column `name` in header; throws std::out_of_range naming it if absent.
  std::size_t column(const std::string& name) const;
};

/// One CSV line (RFC 4180 quoting where a field holds , " or a line break), ending in '\n'.
std::string csv_line(const std::vector<std::string>& fields);

/// Splits one line (without its '\n'); nullopt when a quote is left open (a torn line).
std::optional<std::vector<std::string>> parse_csv_line(std::string_view line);

/// The runs.csv header: the identity columns, the swept scenario keys (`parameters`, e.g.
/// "comms.comm_range_m"), then the metric names. Names already in the header are skipped.
std::vector<std::string> runs_csv_header(const std::vector<std::string>& parameters,
                                         const std::vector<std::string>& metric_names);

/// A scenario key's value as a runs.csv cell: `name` plus its plain value (numbers as numbers,
/// strings without TOML quotes, booleans true/false).
using ParameterValue = std::pair<std::string, std::string>;

/// One run's fields for `header` (from runs_csv_header); a metric the run lacks is left empty,
/// and so is one that does not apply (kNotApplicable). Throws std::logic_error if the run has
/// a metric or parameter the header lacks.
std::vector<std::string> runs_csv_fields(const std::vector<std::string>& header, std::size_t index,
                                         const std::string& configuration,
                                         const std::vector<std::string>& overrides,
                                         std::int64_t iterations, const RunSummary& summary,
                                         const std::vector<ParameterValue>& parameters = {});

/// Whether a runs.csv column holds a scenario key (a swept parameter) rather than a metric:
/// its name has a '.' or is a top-level scenario key (dt_s, ...). No metric is named so.
bool is_parameter_column(const std::string& name);

/// The metric columns of a runs.csv table: neither identity nor parameter columns.
std::vector<std::size_t> metric_columns(const CsvTable& table);

/// The whole table as CSV text.
std::string csv_text(const CsvTable& table);

/// What read_runs_csv found: the table, and how many bytes of the file are whole lines.
struct RunsCsvFile {
  CsvTable table;
  std::size_t valid_bytes = 0;  ///< length of the prefix made of complete, parseable lines
  bool torn_tail = false;       ///< the last line was incomplete (a crash mid-write) and ignored
};

/// Reads a runs.csv. With `allow_torn_tail`, an incomplete last line (no final '\n', an open
/// quote or too few fields) is ignored and reported; any other malformed line, or a header that
/// does not start with kRunIdentityColumns, throws InputError naming the file and line.
RunsCsvFile read_runs_csv(const std::string& path, bool allow_torn_tail);

/// Appends rows to a runs.csv durably: each append() is one write(2) of one whole line on an
/// O_APPEND descriptor, then an fsync, so a kill -9 or power loss leaves at most one torn last
/// line (which read_runs_csv ignores). One process writes a folder at a time (FolderLock).
class RunsCsvAppender {
 public:
  /// Opens `path` for appending after truncating it to `keep_bytes` (dropping a torn tail);
  /// creates it with `header` if it does not exist. Throws std::runtime_error naming the path.
  RunsCsvAppender(const std::string& path, const std::vector<std::string>& header,
                  std::size_t keep_bytes);
  ~RunsCsvAppender();
  RunsCsvAppender(const RunsCsvAppender&) = delete;
  RunsCsvAppender& operator=(const RunsCsvAppender&) = delete;
  /// Writes one row and fsyncs it.
  void append(const std::vector<std::string>& fields);

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace endure
