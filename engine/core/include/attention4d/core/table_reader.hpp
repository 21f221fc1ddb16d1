// One of the tables the project writes (table_text.hpp: fields quoted only where they must be),
// read back row by row with its columns found by name: what the study's group tables and
// report.html read a run's outputs with. Errors name the file and line.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace a4d {

class TableReader {
public:
    // Throws a4d::Error "<path>: cannot open the <what>", or naming an empty file.
    TableReader(const std::string& path, const std::string& what);

    const std::vector<std::string>& header() const { return header_; }
    // Throws a4d::Error "<path>: no column '<name>'".
    std::size_t column(const std::string& name) const;
    // The next row's fields; false at the end. Throws a4d::Error when it has another number of
    // fields than the header.
    bool next(std::vector<std::string>& fields);
    // A field as a number ("" — none — is NaN); throws a4d::Error naming the line otherwise.
    double number(const std::string& text) const;

private:
    std::string path_;
    std::ifstream in_;
    std::vector<std::string> header_;
    std::uint64_t line_ = 1;
};

}  // namespace a4d
