#include "attention4d/core/table_reader.hpp"

#include <cmath>

#include "attention4d/core/error.hpp"
#include "attention4d/core/table_text.hpp"

namespace a4d {

TableReader::TableReader(const std::string& path, const std::string& what) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw Error(path + ": cannot open the " + what);
    if (!read_csv_record(in_, header_)) throw Error(path + ": empty file (a header line was expected)");
}

std::size_t TableReader::column(const std::string& name) const {
    for (std::size_t i = 0; i < header_.size(); ++i)
        if (header_[i] == name) return i;
    throw Error(path_ + ": no column '" + name + "'");
}

bool TableReader::next(std::vector<std::string>& fields) {
    if (!read_csv_record(in_, fields)) return false;
    ++line_;
    if (fields.size() != header_.size()) {
        throw Error(path_ + ": line " + std::to_string(line_) + " has " + std::to_string(fields.size()) + " fields, the header " +
                    std::to_string(header_.size()));
    }
    return true;
}

double TableReader::number(const std::string& text) const {
    if (text.empty()) return std::nan("");
    try {
        std::size_t used = 0;
        const double value = std::stod(text, &used);
        if (used == text.size()) return value;
    } catch (const std::exception&) {
    }
    throw Error(path_ + ": line " + std::to_string(line_) + ": '" + text + "' is not a number");
}

}  // namespace a4d
