#include "endure/io/results_csv.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "endure/core/errors.hpp"
#include "endure/io/atomic_file.hpp"
#include "endure/io/run_output.hpp"
#include "endure/scenario/fields.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

std::size_t CsvTable::column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) throw std::out_of_range("no column " + name);
  return static_cast<std::size_t>(it - header.begin());
}

namespace {

bool needs_quotes(std::string_view f) {
  return f.find_first_of(",\"\r\n") != std::string_view::npos;
}

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw std::runtime_error("cannot write " + path + ": " + what + ": " + std::strerror(err));
}

bool is_identity_column(const std::string& name) {
  return std::find(kRunIdentityColumns.begin(), kRunIdentityColumns.end(), name) !=
         kRunIdentityColumns.end();
}

}  // namespace

std::string csv_line(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) out += ',';
    const std::string& f = fields[i];
    if (!needs_quotes(f)) {
      out += f;
      continue;
    }
    out += '"';
    for (char c : f) {
      if (c == '"') out += '"';
      out += c;
    }
    out += '"';
  }
  out += '\n';
  return out;
}

std::optional<std::vector<std::string>> parse_csv_line(std::string_view line) {
  std::vector<std::string> fields;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (quoted) return std::nullopt;
  fields.push_back(std::move(cur));
  return fields;
}

std::vector<std::string> runs_csv_header(const std::vector<std::string>& parameters,
                                         const std::vector<std::string>& metric_names) {
  std::vector<std::string> header = kRunIdentityColumns;
  for (const auto* names : {&parameters, &metric_names})
    for (const std::string& m : *names)
      if (std::find(header.begin(), header.end(), m) == header.end()) header.push_back(m);
  return header;
}

std::vector<std::string> runs_csv_fields(const std::vector<std::string>& header, std::size_t index,
                                         const std::string& configuration,
                                         const std::vector<std::string>& overrides,
                                         std::int64_t iterations, const RunSummary& summary,
                                         const std::vector<ParameterValue>& parameters) {
  std::string joined;
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    if (i > 0) joined += kOverrideSeparator;
    joined += overrides[i];
  }
  std::vector<std::string> fields = {
      std::to_string(index),        configuration,   std::to_string(iterations),
      std::to_string(summary.seed), summary.policy,  joined,
      summary.scenario_hash,        summary.version, summary.world_hash};
  fields.resize(header.size());
  const auto place = [&](const std::string& name, std::string value) {
    if (is_identity_column(name)) return;
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::logic_error("runs.csv header lacks column " + name);
    fields[static_cast<std::size_t>(it - header.begin())] = std::move(value);
  };
  for (const auto& [name, value] : parameters) place(name, value);
  for (const auto& [name, value] : summary.metrics) place(name, format_number(value));
  return fields;
}

namespace {

// Collects the top-level keys of a scenario (those without a '.').
struct TopLevelKeys {
  std::set<std::string, std::less<>> keys;
  template <class T>
  void field(std::string_view key, const T&) {
    if (key.find('.') == std::string_view::npos) keys.emplace(key);
  }
  template <class E>
  void table_array(std::string_view, const std::vector<E>&) {}
};

}  // namespace

bool is_parameter_column(const std::string& name) {
  static const std::set<std::string, std::less<>> kTopLevel = [] {
    TopLevelKeys v;
    const ScenarioDef def = paper_scenario_def();
    visit_fields(def, v);
    return v.keys;
  }();
  return name.find('.') != std::string::npos || kTopLevel.count(name) > 0;
}

std::vector<std::size_t> metric_columns(const CsvTable& table) {
  std::vector<std::size_t> cols;
  for (std::size_t c = 0; c < table.header.size(); ++c)
    if (!is_identity_column(table.header[c]) && !is_parameter_column(table.header[c]))
      cols.push_back(c);
  return cols;
}

std::string csv_text(const CsvTable& table) {
  std::string out = csv_line(table.header);
  for (const auto& row : table.rows) out += csv_line(row);
  return out;
}

RunsCsvFile read_runs_csv(const std::string& path, bool allow_torn_tail) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(path, "", "no such file");
  if (std::filesystem::is_directory(status))
    throw InputError(path, "", "is a folder, not a runs.csv file");
  // A FIFO would block the read forever and a device never ends.
  if (!std::filesystem::is_regular_file(status))
    throw InputError(path, "", "not a regular file (a device, FIFO or socket)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();

  RunsCsvFile file;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  while (pos < text.size()) {
    ++line_no;
    const std::size_t nl = text.find('\n', pos);
    const bool complete = nl != std::string::npos;
    const std::string_view line(text.data() + pos, (complete ? nl : text.size()) - pos);
    const bool last = !complete || nl + 1 == text.size();
    auto fields = complete ? parse_csv_line(line) : std::nullopt;
    const bool header = line_no == 1;
    const std::size_t width = header ? 0 : file.table.header.size();
    const bool bad = !fields || (!header && fields->size() != width);
    if (bad) {
      // Only the last line can be torn by a crash; anything else is damage or a foreign file.
      if (allow_torn_tail && last && !header) {
        file.torn_tail = true;
        break;
      }
      throw InputError(path, "line " + std::to_string(line_no),
                       fields ? "expected " + std::to_string(width) + " fields, found " +
                                    std::to_string(fields->size())
                              : "incomplete line (unterminated quote or no line end)");
    }
    if (header) {
      if (fields->size() < kRunIdentityColumns.size() ||
          !std::equal(kRunIdentityColumns.begin(), kRunIdentityColumns.end(), fields->begin()))
        throw InputError(
            path, "line 1",
            "not a runs.csv header (expected it to start with index,configuration,...)");
      file.table.header = std::move(*fields);
    } else {
      file.table.rows.push_back(std::move(*fields));
    }
    pos = nl + 1;
    file.valid_bytes = pos;
  }
  if (file.table.header.empty()) throw InputError(path, "", "empty file: no runs.csv header");
  return file;
}

RunsCsvAppender::RunsCsvAppender(const std::string& path, const std::vector<std::string>& header,
                                 std::size_t keep_bytes)
    : path_(path) {
  // A new file starts with its header written atomically, so no crash can leave a torn header.
  const bool exists = std::filesystem::exists(path);
  if (!exists) write_file_atomically(path, csv_line(header));
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) fail(path, "cannot open", errno);
  // Drop a torn last line so the next row starts on a line of its own.
  if (exists && ::ftruncate(fd_, static_cast<off_t>(keep_bytes)) != 0)
    fail(path, "cannot truncate", errno);
}

RunsCsvAppender::~RunsCsvAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void RunsCsvAppender::append(const std::vector<std::string>& fields) {
  const std::string line = csv_line(fields);
  struct stat before {};
  if (::fstat(fd_, &before) != 0) fail(path_, "cannot stat", errno);
  // One write(2) per row with O_APPEND: the row lands whole at the end or, on a short write
  // (disk full), is cut off again, so the file only ever holds whole rows.
  ssize_t n = -1;
  do {
    n = ::write(fd_, line.data(), line.size());
  } while (n < 0 && errno == EINTR);
  if (n != static_cast<ssize_t>(line.size())) {
    const int err = n < 0 ? errno : ENOSPC;
    if (n > 0 && ::ftruncate(fd_, before.st_size) != 0)
      fail(path_, "cannot undo a short write", errno);
    fail(path_, "write failed", err);
  }
  if (::fsync(fd_) != 0) fail(path_, "fsync failed", errno);
}

}  // namespace endure
