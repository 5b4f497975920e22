#include "seqsim/evaluation/retrieval.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

struct Token {
  std::string_view text;
  std::size_t line;
};

std::vector<Token> tokenize(std::string_view text) {
  std::vector<Token> tokens;
  std::size_t line = 1;
  std::size_t k = 0;
  while (k < text.size()) {
    const char c = text[k];
    if (c == '\n') ++line;
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++k;
      continue;
    }
    const std::size_t start = k;
    while (k < text.size() && !std::isspace(static_cast<unsigned char>(text[k]))) ++k;
    tokens.push_back({text.substr(start, k - start), line});
  }
  return tokens;
}

class TokenReader {
 public:
  TokenReader(std::vector<Token> tokens, const std::string& path) : tokens_(std::move(tokens)), path_(path) {}

  bool done() const { return next_ == tokens_.size(); }
  /// Line of the next token, or of the last one at the end.
  std::size_t line() const {
    if (tokens_.empty()) return 1;
    return tokens_[std::min(next_, tokens_.size() - 1)].line;
  }
  const Token& word(const std::string& expected) {
    if (done()) throw InputError(path_, line(), "file ends where " + expected + " was expected");
    return tokens_[next_++];
  }
  long count(const std::string& expected) {
    const Token& token = word(expected);
    long value = 0;
    const auto [end, error] = std::from_chars(token.text.data(), token.text.data() + token.text.size(), value);
    if (error != std::errc() || end != token.text.data() + token.text.size() || value < 0)
      throw InputError(path_, token.line,
                       "expected " + expected + " (a non-negative integer), found '" + std::string(token.text) + "'");
    return value;
  }

 private:
  std::vector<Token> tokens_;
  std::size_t next_ = 0;
  const std::string& path_;
};

}  // namespace

Classification parse_cla(std::string_view text, const std::string& path) {
  TokenReader in(tokenize(text), path);
  const Token& magic = in.word("the header 'PSB 1'");
  if (magic.text != "PSB") throw InputError(path, magic.line, "not a PSB classification file: expected 'PSB 1'");
  const Token& version = in.word("the format version");
  if (version.text != "1")
    throw InputError(path, version.line, "unsupported PSB format version '" + std::string(version.text) + "'");
  const std::size_t header_line = in.line();
  const long class_count = in.count("the number of classes");
  const long model_count = in.count("the number of models");

  Classification classification;
  classification.path = path;
  classification.model_count = static_cast<std::size_t>(model_count);
  std::map<long, std::string> class_of_model;
  std::set<std::string> class_names;
  long listed = 0;
  for (long c = 0; c < class_count; ++c) {
    ShapeClass shape_class;
    const std::string which = "class " + std::to_string(c + 1) + " of " + std::to_string(class_count);
    const Token& name = in.word("the name of " + which);
    shape_class.name = std::string(name.text);
    shape_class.line = name.line;
    shape_class.parent = std::string(in.word("the parent of class " + shape_class.name).text);
    if (!class_names.insert(shape_class.name).second)
      throw InputError(path, name.line, "class " + shape_class.name + " is defined twice");
    const long members = in.count("the model count of class " + shape_class.name);
    for (long m = 0; m < members; ++m) {
      const std::size_t id_line = in.line();
      const long id = in.count("model id " + std::to_string(m + 1) + " of " + std::to_string(members) + " in class " +
                               shape_class.name);
      const auto [previous, inserted] = class_of_model.emplace(id, shape_class.name);
      if (!inserted)
        throw InputError(path, id_line,
                         "model " + std::to_string(id) + " is listed in class " + previous->second + " and again in " +
                             shape_class.name);
      shape_class.models.push_back(id);
    }
    listed += members;
    classification.classes.push_back(std::move(shape_class));
  }
  if (!in.done())
    throw InputError(path, in.line(), "unexpected text after the last of " + std::to_string(class_count) + " classes");
  if (listed != model_count)
    throw InputError(path, header_line,
                     "the header announces " + std::to_string(model_count) + " models but the classes list " +
                         std::to_string(listed));
  for (const ShapeClass& shape_class : classification.classes)
    if (shape_class.parent != "0" && !class_names.count(shape_class.parent))
      throw InputError(path, shape_class.line,
                       "class " + shape_class.name + " names parent " + shape_class.parent + ", which is not a class");
  return classification;
}

Classification read_cla(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open class file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "cannot read class file");
  return parse_cla(text.str(), path);
}

RetrievalStatistics retrieval_statistics(const Eigen::MatrixXd& distances, const Classification& classification) {
  if (distances.rows() != distances.cols())
    throw NumericalError("retrieval: the distance matrix is " + std::to_string(distances.rows()) + " x " +
                         std::to_string(distances.cols()) + ", not square");
  // Dense labels over the classified models only.
  std::vector<long> models;
  std::vector<std::size_t> label;
  std::vector<std::size_t> class_size;
  for (const ShapeClass& shape_class : classification.classes) {
    for (long id : shape_class.models) {
      if (id >= distances.rows())
        throw InputError(classification.path, shape_class.line,
                         "class " + shape_class.name + " lists model " + std::to_string(id) +
                             ", but the distance matrix has only " + std::to_string(distances.rows()) + " rows");
      models.push_back(id);
      label.push_back(class_size.size());
    }
    class_size.push_back(shape_class.models.size());
  }
  const std::size_t m = models.size();
  constexpr std::size_t e_measure_depth = 32;  // PSB: the first 32 results, about one screen

  RetrievalStatistics stats;
  std::vector<std::size_t> ranked;
  for (std::size_t q = 0; q < m; ++q) {
    const std::size_t relevant = class_size[label[q]] - 1;
    if (relevant == 0) continue;
    ranked.clear();
    for (std::size_t k = 0; k < m; ++k) {
      if (k == q) continue;
      ranked.push_back(k);
    }
    const auto row = distances.row(models[q]);
    // A NaN distance (a descriptor that could not describe a model) ranks last: never retrieved
    // ahead of a model whose distance is known.
    const auto rank_key = [](double d) { return std::isnan(d) ? std::numeric_limits<double>::infinity() : d; };
    std::sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) {
      const double da = rank_key(row(models[a])), db = rank_key(row(models[b]));
      return da < db || (da == db && models[a] < models[b]);
    });
    const std::size_t e_depth = std::min(e_measure_depth, ranked.size());
    std::size_t hits = 0, hits_first_tier = 0, hits_second_tier = 0, hits_e = 0;
    double dcg = 0.0, precision_sum = 0.0;
    for (std::size_t rank = 1; rank <= ranked.size(); ++rank) {
      if (label[ranked[rank - 1]] != label[q]) continue;
      ++hits;
      if (rank <= relevant) ++hits_first_tier;
      if (rank <= 2 * relevant) ++hits_second_tier;
      if (rank <= e_depth) ++hits_e;
      dcg += rank == 1 ? 1.0 : 1.0 / std::log2(static_cast<double>(rank));
      precision_sum += static_cast<double>(hits) / static_cast<double>(rank);
    }
    double ideal_dcg = 1.0;
    for (std::size_t rank = 2; rank <= relevant; ++rank) ideal_dcg += 1.0 / std::log2(static_cast<double>(rank));
    const double R = static_cast<double>(relevant);
    const double precision_e = static_cast<double>(hits_e) / static_cast<double>(e_depth);
    const double recall_e = static_cast<double>(hits_e) / R;

    ++stats.queries;
    stats.nearest_neighbor += label[ranked.front()] == label[q] ? 1.0 : 0.0;
    stats.first_tier += static_cast<double>(hits_first_tier) / R;
    stats.second_tier += static_cast<double>(hits_second_tier) / R;
    stats.e_measure += hits_e == 0 ? 0.0 : 2.0 * precision_e * recall_e / (precision_e + recall_e);
    stats.dcg += dcg / ideal_dcg;
    stats.mean_average_precision += precision_sum / R;
  }
  if (stats.queries == 0)
    throw NumericalError("retrieval: no class in " + classification.path + " has two models, so there is no query");
  const double n = static_cast<double>(stats.queries);
  stats.nearest_neighbor /= n;
  stats.first_tier /= n;
  stats.second_tier /= n;
  stats.e_measure /= n;
  stats.dcg /= n;
  stats.mean_average_precision /= n;
  return stats;
}

}  // namespace seqsim
