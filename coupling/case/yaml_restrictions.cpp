#include "coupling/case/yaml_restrictions.hpp"

#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "coupling/case/case_error.hpp"

namespace isph {

namespace {

/// Where a quoted scalar opening at `open` closes on the same line, or npos.
std::size_t closing_quote(const std::string &text, std::size_t open) {
  const char quote = text[open];
  for (std::size_t i = open + 1; i < text.size() && text[i] != '\n'; ++i) {
    if (quote == '"' && text[i] == '\\') {
      ++i;  // an escaped character
    } else if (text[i] == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') ++i;  // '' inside '...'
      else return i;
    }
  }
  return std::string::npos;
}

class Restrictions : public YAML::EventHandler {
 public:
  Restrictions(const std::string &text, const CaseSource &source) : text_(text), source_(source) {}

  [[noreturn]] void fail(const YAML::Mark &mark, const std::string &message) const {
    throw CaseError(source_.locate("", mark), "", message);
  }
  std::size_t last_position() const { return last_; }

  void OnDocumentStart(const YAML::Mark &) override {
    ++documents_;
    first_node_ = true;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark &mark, YAML::anchor_t) override { seen(mark); }
  void OnAlias(const YAML::Mark &mark, YAML::anchor_t) override {
    fail(mark, "aliases (*name) are not supported in a case file; write the value out");
  }
  void OnAnchor(const YAML::Mark &mark, const std::string &name) override {
    fail(mark, "anchors (&" + name + ") are not supported in a case file; write the value out where it is used");
  }
  void OnScalar(const YAML::Mark &mark, const std::string &, YAML::anchor_t, const std::string &) override {
    seen(mark);
    const auto at = static_cast<std::size_t>(mark.pos);
    if (at < text_.size() && (text_[at] == '"' || text_[at] == '\'') && closing_quote(text_, at) == std::string::npos)
      fail(mark, "unclosed quote: a quoted value must end on its line");
  }
  void OnSequenceStart(const YAML::Mark &mark, const std::string &, YAML::anchor_t, YAML::EmitterStyle::value) override { seen(mark); }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark &mark, const std::string &, YAML::anchor_t, YAML::EmitterStyle::value) override { seen(mark); }
  void OnMapEnd() override {}

 private:
  void seen(const YAML::Mark &mark) {
    const auto at = static_cast<std::size_t>(std::max(mark.pos, 0));
    if (documents_ > 1 && first_node_) {
      // yaml-cpp 0.7 does not consume a token it cannot place (a ',' outside a flow collection) and
      // reports an empty document at it again and again (yaml-cpp issue #1040): a "second
      // document" that starts where the first one was is that token.
      if (at <= last_ && at < text_.size())
        fail(mark, std::string("invalid YAML: unexpected '") + text_[at] + "'");
      fail(mark, "a second YAML document; a case file holds one (remove the '---' and what follows, or merge them)");
    }
    first_node_ = false;
    last_ = at;
  }

  const std::string &text_;
  const CaseSource &source_;
  std::size_t last_ = 0;
  int documents_ = 0;
  bool first_node_ = false;
};

/// The mark of a byte offset of the text.
YAML::Mark mark_of(const std::string &text, std::size_t pos) {
  YAML::Mark m = YAML::Mark::null_mark();
  m.pos = static_cast<int>(pos);
  m.line = 0;
  m.column = 0;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++m.line;
      m.column = 0;
    } else {
      ++m.column;
    }
  }
  return m;
}

}  // namespace

void check_yaml_restrictions(const std::string &yaml, const CaseSource &source) {
  std::istringstream in(yaml);
  YAML::Parser parser(in);
  Restrictions restrictions(yaml, source);
  try {
    while (parser.HandleNextDocument(restrictions)) {
    }
  } catch (const YAML::ParserException &e) {
    // A quote left open to the end of the file: the parser stops at the end; point at the quote,
    // the first one after the last node it read.
    if (e.msg.find("EOF in scalar") != std::string::npos)
      for (std::size_t i = restrictions.last_position(); i < yaml.size(); ++i)
        if ((yaml[i] == '"' || yaml[i] == '\'') && closing_quote(yaml, i) == std::string::npos)
          restrictions.fail(mark_of(yaml, i), "unclosed quote: a quoted value must end on its line");
    throw CaseError(source.locate("", e.mark), "", "invalid YAML: " + e.msg);
  }
}

}  // namespace isph
