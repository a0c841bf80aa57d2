#pragma once
// CSV fields as RFC 4180 has them (and pandas.read_csv, Python's csv module and spreadsheets read
// them): a field with a comma, a double quote, a line break or a leading or trailing space is
// enclosed in double quotes, its double quotes doubled; every other field is written as it is.
#include <cstdint>
#include <string>
#include <string_view>

namespace swarm::exporter::csv {

std::string field(std::string_view text);
// The shortest text that reads back as exactly `v` (std::to_chars); "" for a NaN (pandas: NaN).
std::string number(double v);
std::string number(std::int64_t v);

}  // namespace swarm::exporter::csv
