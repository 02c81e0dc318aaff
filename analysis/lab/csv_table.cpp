#include "lab/csv_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string_view>
#include <system_error>

#include "core/error.hpp"

namespace millsim::lab {

namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// Into `out`, reused row to row: a million-row gyro file would otherwise allocate a vector a row.
void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

}  // namespace

[[noreturn]] void fail_at(const std::string& file, int line, const std::string& what) {
  throw InputError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what);
}

CsvTable read_csv(const std::string& path, const std::vector<std::string>& required_columns,
                  const std::string& optional_prefix) {

  // An ifstream opens a directory without complaint on Linux, so ask first.
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail_at(path, 0, "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) fail_at(path, 0, "not a regular file");
  // Line by line through a 1 MB buffer: a lab file of a million rows is ~70 MB, and holding it
  // whole costs that much memory and as many fresh pages (docs/performance.md).
  constexpr std::size_t kBuffer = 1 << 20;
  const std::unique_ptr<char[]> buffer(new char[kBuffer]);  // not zeroed: small files pay nothing
  std::ifstream in;
  in.rdbuf()->pubsetbuf(buffer.get(), static_cast<std::streamsize>(kBuffer));
  in.open(path, std::ios::binary);
  if (!in) fail_at(path, 0, "cannot open for reading");
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);

  CsvTable table;
  std::vector<std::string> header;
  int header_line = 0;
  std::vector<std::size_t> pick;  // header index of each column kept
  std::vector<std::string_view> fields;
  std::vector<double> row;
  std::string text;

  for (int line_no = 1; std::getline(in, text); ++line_no) {
    std::string_view line(text);
    if (line_no == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view content = trim(line);
    if (content.empty() || content.front() == '#') continue;

    split(content, fields);
    if (header.empty()) {
      header_line = line_no;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i].empty())
          fail_at(path, line_no, "header field " + std::to_string(i + 1) + " is empty (a trailing comma?)");
        for (const auto& seen : header)
          if (seen == fields[i]) fail_at(path, line_no, "column '" + seen + "' appears twice in the header");
        header.emplace_back(fields[i]);
      }
      std::vector<std::string> wanted = required_columns.empty() ? header : required_columns;
      if (!optional_prefix.empty() && !required_columns.empty())
        for (const auto& name : header)
          if (name.rfind(optional_prefix, 0) == 0 &&
              std::find(required_columns.begin(), required_columns.end(), name) == required_columns.end())
            wanted.push_back(name);
      for (const auto& name : wanted) {
        std::size_t i = 0;
        while (i < header.size() && header[i] != name) ++i;
        if (i == header.size()) fail_at(path, line_no, "missing column '" + name + "' (the header has " + join(header) + ")");
        pick.push_back(i);
      }
      table.columns = wanted;
      table.rows = Rows(pick.size());
      row.resize(pick.size());
      continue;
    }

    if (table.line.empty() && !ec) {
      // Room for the rows the file's size allows at the first row's length (at least 16 bytes),
      // so the cells of a long file never regrow; too much only in address space, since pages
      // are touched as rows arrive.
      const std::size_t rows = static_cast<std::size_t>(file_size / std::max<std::size_t>(text.size() + 1, 16)) + 1;
      table.rows.reserve(rows);
      table.line.reserve(rows);
    }
    if (fields.size() != header.size()) {
      // More fields than names is the usual sign of a decimal comma (1,5 for 1.5).
      const std::string hint =
          fields.size() > header.size() ? " (decimal commas? numbers must use '.')" : " (a missing value?)";
      fail_at(path, line_no, std::to_string(fields.size()) + " fields, but the header (line " + std::to_string(header_line) +
                        ") has " + std::to_string(header.size()) + hint);
    }

    for (std::size_t j = 0; j < pick.size(); ++j) {
      std::string_view cell = fields[pick[j]];
      const auto where = [&] { return "column '" + header[pick[j]] + "': "; };
      if (cell.empty()) fail_at(path, line_no, where() + "empty cell");
      // from_chars refuses a leading '+', which some loggers write; nothing else is relaxed.
      std::string_view digits = cell;
      if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-' && digits[1] != '+') digits.remove_prefix(1);
      double v = 0;
      const auto [end, err] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
      if (err == std::errc::result_out_of_range) fail_at(path, line_no, where() + "'" + std::string(cell) + "' is out of range");
      if (err != std::errc() || end != digits.data() + digits.size())
        fail_at(path, line_no, where() + "'" + std::string(cell) + "' is not a number");
      if (!std::isfinite(v))
        fail_at(path, line_no, where() + "'" + std::string(cell) +
                          "' is not a finite number (a dropped sample? delete the row: gaps are checked, never filled)");
      row[j] = v;
    }
    table.rows.append(row.data());
    table.line.push_back(line_no);
  }

  if (in.bad()) fail_at(path, 0, "read error");
  if (header.empty()) fail_at(path, 0, "empty file (no header row)");
  return table;
}

}  // namespace millsim::lab
