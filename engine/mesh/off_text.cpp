#include "engine/mesh/off_text.h"

#include <sstream>
#include <vector>

#include "engine/io/text_excerpt.h"
#include "engine/mesh/mesh_error.h"

namespace atlas {

std::string off_geometry(const std::string& path, const std::string& text) {
  // The non-blank lines without their comments, with their line numbers.
  std::vector<std::pair<long, std::vector<std::string>>> lines;
  std::istringstream in(text);
  long number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    line = line.substr(0, line.find('#'));
    std::istringstream ls(line);
    std::vector<std::string> words;
    for (std::string w; ls >> w;) words.push_back(w);
    if (!words.empty()) lines.emplace_back(number, std::move(words));
  }
  if (lines.empty()) throw MeshError(path, "holds only comments");
  std::vector<std::string> header = lines[0].second;
  size_t next = 1;
  const std::string keyword = header[0];
  if (keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0 ||
      keyword.find_first_of("4n") != std::string::npos)
    throw MeshError(path, "line " + std::to_string(lines[0].first) + ": '" + keyword +
                              "' is not a 3-D OFF keyword ([ST][C][N]OFF)");
  header.erase(header.begin());
  if (header.empty()) {
    if (next >= lines.size()) throw MeshError(path, "the header has no vertex and face counts");
    header = lines[next++].second;
  }
  if (header.size() < 2) throw MeshError(path, "the header needs the vertex and face counts");
  long nv = 0, nf = 0;
  try {
    nv = std::stol(header[0]);
    nf = std::stol(header[1]);
  } catch (const std::exception&) {
    throw MeshError(path, "the header's counts " + quoted_excerpt(header[0] + " " + header[1]) + " are not whole numbers");
  }
  // The data lines are those after the header's one or two (found by fuzzing: counts that the file's
  // lines could hold only with the header's own read past the end).
  const size_t data = lines.size() - next;
  if (nv < 0 || nf < 0 || size_t(nv) + size_t(nf) > data)
    throw MeshError(path, "header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                              " faces but the file has " + std::to_string(data) + " lines of data");
  std::ostringstream out;
  out << "OFF\n" << nv << " " << nf << " 0\n";
  for (long v = 0; v < nv; ++v, ++next) {
    const auto& [line, words] = lines[next];
    if (words.size() < 3) throw MeshError(path, "line " + std::to_string(line) + ": a vertex needs three coordinates");
    out << words[0] << " " << words[1] << " " << words[2] << "\n";
  }
  for (long f = 0; f < nf && next < lines.size(); ++f, ++next) {
    const auto& [line, words] = lines[next];
    long k = 0;
    try {
      k = std::stol(words[0]);
    } catch (const std::exception&) {
      throw MeshError(path, "line " + std::to_string(line) + ": a face starts with its corner count, not " +
                                quoted_excerpt(words[0]));
    }
    if (k < 0 || size_t(k) + 1 > words.size())
      throw MeshError(path, "line " + std::to_string(line) + ": a face of " + std::to_string(k) + " corners lists " +
                                std::to_string(words.size() - 1) + " values");
    for (long i = 0; i <= k; ++i) out << (i ? " " : "") << words[size_t(i)];
    out << "\n";
  }
  return out.str();
}

}  // namespace atlas
