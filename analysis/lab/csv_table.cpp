#include "lab/csv_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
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

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return out;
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
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_at(path, 0, "cannot open for reading");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail_at(path, 0, "read error");

  std::string_view rest(text);
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);

  CsvTable table;
  std::vector<std::string> header;
  int header_line = 0;
  std::vector<std::size_t> pick;  // header index of each column kept

  for (int line_no = 1; !rest.empty(); ++line_no) {
    const auto nl = rest.find('\n');
    std::string_view line = rest.substr(0, nl);
    rest.remove_prefix(nl == std::string_view::npos ? rest.size() : nl + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view content = trim(line);
    if (content.empty() || content.front() == '#') continue;

    const auto fields = split(content);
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
      continue;
    }

    if (fields.size() != header.size()) {
      // More fields than names is the usual sign of a decimal comma (1,5 for 1.5).
      const std::string hint =
          fields.size() > header.size() ? " (decimal commas? numbers must use '.')" : " (a missing value?)";
      fail_at(path, line_no, std::to_string(fields.size()) + " fields, but the header (line " + std::to_string(header_line) +
                        ") has " + std::to_string(header.size()) + hint);
    }

    std::vector<double> row(pick.size());
    for (std::size_t j = 0; j < pick.size(); ++j) {
      std::string_view cell = fields[pick[j]];
      const std::string where = "column '" + header[pick[j]] + "': ";
      if (cell.empty()) fail_at(path, line_no, where + "empty cell");
      // from_chars refuses a leading '+', which some loggers write; nothing else is relaxed.
      std::string_view digits = cell;
      if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-' && digits[1] != '+') digits.remove_prefix(1);
      double v = 0;
      const auto [end, err] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
      if (err == std::errc::result_out_of_range) fail_at(path, line_no, where + "'" + std::string(cell) + "' is out of range");
      if (err != std::errc() || end != digits.data() + digits.size())
        fail_at(path, line_no, where + "'" + std::string(cell) + "' is not a number");
      if (!std::isfinite(v))
        fail_at(path, line_no, where + "'" + std::string(cell) +
                          "' is not a finite number (a dropped sample? delete the row: gaps are checked, never filled)");
      row[j] = v;
    }
    table.rows.push_back(std::move(row));
    table.line.push_back(line_no);
  }

  if (header.empty()) fail_at(path, 0, "empty file (no header row)");
  return table;
}

}  // namespace millsim::lab
