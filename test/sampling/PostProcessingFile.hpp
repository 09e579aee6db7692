// A reader of postProcessing files in OpenFOAM's layouts, for the tests: "# Probe i (x y z)"
// or "# Location i (x y z)" lines, other "#" comment lines, then rows of a time and values
// (scalars, "nan", or vectors "(x y z)").
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/Vec3.hpp"

namespace pcisph::test {

struct PostProcessingFile
{
    std::vector<std::string> comments;     ///< every "#" line, without the "#"
    std::vector<Vec3> points;              ///< from "# Probe i (..)" / "# Location i (..)", in order
    std::vector<double> times;             ///< first column of each row
    std::vector<std::vector<double>> rows; ///< the values after the time (vectors flattened)
    std::vector<std::string> rowText;      ///< each row as written

    static double number(const std::string& s)
    {
        if (s == "nan") return std::nan("");
        std::size_t used = 0;
        const double v = std::stod(s, &used);
        if (used != s.size()) throw std::runtime_error("not a number: '" + s + "'");
        return v;
    }

    static PostProcessingFile read(const std::filesystem::path& file)
    {
        std::ifstream in(file);
        if (!in) throw std::runtime_error("cannot open " + file.string());
        PostProcessingFile f;
        std::string line;
        while (std::getline(in, line)) {
            if (line.empty()) continue;
            if (line[0] == '#') {
                f.comments.push_back(line.substr(1));
                std::istringstream is(line.substr(1));
                std::string word;
                long index;
                // "# Probe 0 (x y z)" names a point; "#  Probe  0  1  2" is the column header.
                if ((is >> word) && (word == "Probe" || word == "Location") && (is >> index) &&
                    (is >> std::ws).peek() == '(') {
                    if (index != long(f.points.size()))
                        throw std::runtime_error("point " + std::to_string(index) + " out of order");
                    char c;
                    Vec3 p;
                    is >> c >> p.x >> p.y >> p.z >> c;
                    if (!is || c != ')') throw std::runtime_error("bad point line: " + line);
                    f.points.push_back(p);
                }
                continue;
            }
            std::string spaced;
            for (char c : line) {
                if (c == '(' || c == ')') spaced += ' ';
                else spaced += c;
            }
            std::istringstream is(spaced);
            std::string tok;
            std::vector<double> values;
            while (is >> tok) values.push_back(number(tok));
            if (values.empty()) continue;
            f.times.push_back(values.front());
            f.rows.emplace_back(values.begin() + 1, values.end());
            f.rowText.push_back(line);
        }
        return f;
    }
};

} // namespace pcisph::test
