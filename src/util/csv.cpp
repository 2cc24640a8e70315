#include "multi_robot_guidance/util/csv.h"

#include <algorithm>
#include <exception>
#include <sstream>
#include <stdexcept>

namespace mrg {

std::string trimBlanks(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(trimBlanks(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::vector<std::string> readCsvHeader(std::istream& in, int* line_number) {
  std::vector<std::string> header;
  readCsvRow(in, line_number, &header);
  return header;
}

bool readCsvRow(std::istream& in, int* line_number, std::vector<std::string>* fields) {
  std::string line;
  while (std::getline(in, line)) {
    ++*line_number;
    if (trimBlanks(line).empty()) continue;
    *fields = splitCsvLine(line);
    return true;
  }
  fields->clear();
  return false;
}

IntParse parseInt(const std::string& text, long long* value) {
  if (text.empty()) return IntParse::NotInteger;
  size_t used = 0;
  try {
    *value = std::stoll(text, &used);
  } catch (const std::out_of_range&) {
    return IntParse::OutOfRange;
  } catch (const std::exception&) {
    return IntParse::NotInteger;
  }
  return used == text.size() ? IntParse::Ok : IntParse::NotInteger;
}

std::string csvTextProblem(const std::string& text) {
  if (text.compare(0, 2, "\xFF\xFE") == 0 || text.compare(0, 2, "\xFE\xFF") == 0) {
    return "the file is UTF-16 (it starts with a UTF-16 byte-order mark); save it as UTF-8 or ASCII";
  }
  if (text.find('\0') != std::string::npos) {
    return "the file has NUL bytes (UTF-16 or UTF-32 text, or not text at all); save it as UTF-8 or ASCII";
  }
  for (size_t cr = text.find('\r'); cr != std::string::npos; cr = text.find('\r', cr + 1)) {
    if (cr + 1 == text.size() || text[cr + 1] != '\n') {
      return "the file has CR-only line endings (a carriage return not followed by a line feed); save it "
             "with LF or CRLF line endings";
    }
  }
  return "";
}

std::string withoutUtf8Bom(const std::string& text) {
  return text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? text.substr(3) : text;
}

std::vector<size_t> csvColumns(const std::vector<std::string>& header,
                               const std::vector<std::string>& required, std::string* problem) {
  problem->clear();
  for (size_t c = 0; c < header.size(); ++c) {
    const auto here = header.begin() + static_cast<std::ptrdiff_t>(c);
    const auto first = std::find(header.begin(), here, header[c]);
    if (!header[c].empty() && first != here) {
      *problem = "the header has column '" + header[c] + "' twice (columns " +
                 std::to_string(first - header.begin() + 1) + " and " + std::to_string(c + 1) + ")";
      return {};
    }
  }
  std::vector<size_t> column(required.size());
  for (size_t r = 0; r < required.size(); ++r) {
    const auto it = std::find(header.begin(), header.end(), required[r]);
    if (it == header.end()) {
      *problem = "the header has no column '" + required[r] + "'";
      return {};
    }
    column[r] = static_cast<size_t>(it - header.begin());
  }
  return column;
}

}  // namespace mrg
