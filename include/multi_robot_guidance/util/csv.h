#pragma once
// Reading the project's CSV inputs (instances, observed decisions): the text checks, the line
// split, integer fields and the header's columns, once for every reader. Each reader throws its
// own error type with "FILE:LINE: what".
#include <istream>
#include <string>
#include <vector>

namespace mrg {

// `s` without leading and trailing blanks (space, tab, CR, LF).
std::string trimBlanks(const std::string& s);

// The comma-separated fields of a line, each trimmed (no quoting: the project's CSVs have none);
// a trailing comma gives a last empty field.
std::vector<std::string> splitCsvLine(const std::string& line);

// The header: the fields of the first non-blank line of `in` (empty at the end of the stream);
// `line_number` counts the lines read.
std::vector<std::string> readCsvHeader(std::istream& in, int* line_number);
// The next non-blank line's fields into `fields`; false at the end of the stream. `line_number`
// counts the lines read (the row's own at return).
bool readCsvRow(std::istream& in, int* line_number, std::vector<std::string>* fields);

// How an integer field reads: a number, not an integer at all, or an integer too large for
// 64 bits (std::stoll's out_of_range).
enum class IntParse { Ok, NotInteger, OutOfRange };
IntParse parseInt(const std::string& text, long long* value);

// What is wrong with `text` as a CSV file, "" when nothing: UTF-16 (a UTF-16 byte-order mark),
// NUL bytes (UTF-16 or UTF-32 text, or not text), CR-only line endings (read as they are, they
// would give only "the header has no column ..."). Each message says how to save it instead.
std::string csvTextProblem(const std::string& text);
// `text` without a leading UTF-8 byte-order mark.
std::string withoutUtf8Bom(const std::string& text);

// Where each of `required` is in `header`; "" in `problem` when all are there and no name is
// given twice, else what is wrong ("the header has no column 'x'", "the header has column 'x'
// twice (columns 2 and 5)") and an empty result.
std::vector<size_t> csvColumns(const std::vector<std::string>& header,
                               const std::vector<std::string>& required, std::string* problem);

}  // namespace mrg
