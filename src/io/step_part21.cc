#include "io/step_part21.h"

#include <fmt/format.h>

#include <cctype>
#include <charconv>

#include "archimedes/core/error.h"

namespace archimedes::io::part21 {

namespace {

bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

std::string Upper(std::string_view name) {
  std::string out(name);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// A position in the text that skips comments and counts lines.
class Cursor {
 public:
  Cursor(std::string_view text, std::size_t pos, int line) : text_(text), pos_(pos), line_(line) {}

  std::size_t pos() const { return pos_; }
  int line() const { return line_; }
  bool AtEnd() {
    SkipSpace();
    return pos_ >= text_.size();
  }
  char Peek() {
    SkipSpace();
    return pos_ < text_.size() ? text_[pos_] : '\0';
  }
  void Advance() { Step(); }

  void SkipSpace() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '*') {
        pos_ += 2;
        while (pos_ < text_.size() &&
               !(text_[pos_] == '*' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '/'))
          Step();
        pos_ = std::min(pos_ + 2, text_.size());
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        Step();
      } else {
        return;
      }
    }
  }

  std::string_view Name() {
    SkipSpace();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && IsNameChar(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }

  // A quoted string ('' stands for one quote), the cursor on its opening quote.
  std::string QuotedString() {
    const char quote = text_[pos_];
    Step();
    std::string out;
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      Step();
      if (c != quote) {
        out.push_back(c);
      } else if (quote == '\'' && pos_ < text_.size() && text_[pos_] == '\'') {
        out.push_back(c);
        Step();
      } else {
        return out;
      }
    }
    throw std::invalid_argument("a string is not closed");
  }

  // Past the first character outside strings and comments that `done` accepts (it sees
  // every such character); false at the end of the text.
  template <typename Done>
  bool SkipPast(Done done) {
    while (pos_ < text_.size()) {
      const char c = Peek();
      if (c == '\'' || c == '"') {
        QuotedString();
        continue;
      }
      if (pos_ >= text_.size()) return false;  // only comments and space were left
      Step();
      if (done(c)) return true;
    }
    return false;
  }

  // Past the parameter list whose '(' is under the cursor.
  void SkipBalanced() {
    int depth = 0;
    const bool closed = SkipPast([&](char c) {
      if (c == '(') ++depth;
      return c == ')' && --depth == 0;
    });
    if (!closed) throw std::invalid_argument("a parameter list is not closed");
  }

  // Up to and past the next ';' outside strings and comments.
  void SkipStatement() {
    SkipPast([](char c) { return c == ';'; });
  }

  Value ParseValue() {
    const char c = Peek();
    Value v;
    if (c == '$' || c == '*') {
      Step();
    } else if (c == '\'' || c == '"') {
      v.kind = Value::Kind::kString;
      v.text = QuotedString();
    } else if (c == '.') {
      Step();
      const std::size_t start = pos_;
      while (pos_ < text_.size() && text_[pos_] != '.') ++pos_;
      if (pos_ >= text_.size()) throw std::invalid_argument("an enumeration is not closed");
      v.kind = Value::Kind::kEnum;
      v.text = std::string(text_.substr(start, pos_ - start));
      ++pos_;
    } else if (c == '#') {
      Step();
      v.kind = Value::Kind::kRef;
      v.ref = Integer();
    } else if (c == '(') {
      v.kind = Value::Kind::kList;
      v.items = ParseList();
    } else if (c == '+' || c == '-' || std::isdigit(static_cast<unsigned char>(c))) {
      v.kind = Value::Kind::kNumber;
      v.number = Number();
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      v.kind = Value::Kind::kTyped;
      v.text = Upper(Name());
      if (Peek() != '(')
        throw std::invalid_argument(fmt::format("'{}' is not followed by '('", v.text));
      v.items = ParseList();
    } else {
      throw std::invalid_argument(c == '\0' ? "the entity ends early"
                                            : fmt::format("unexpected '{}'", c));
    }
    return v;
  }

  std::vector<Value> ParseList() {
    if (Peek() != '(') throw std::invalid_argument("expected '('");
    Step();
    std::vector<Value> items;
    if (Peek() == ')') {
      Step();
      return items;
    }
    while (true) {
      items.push_back(ParseValue());
      const char c = Peek();
      Step();
      if (c == ')') return items;
      if (c != ',')
        throw std::invalid_argument(c == '\0' ? "the entity ends early"
                                              : fmt::format("expected ',' or ')', found '{}'", c));
    }
  }

 private:
  void Step() {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }

  std::int64_t Integer() {
    std::int64_t value = 0;
    const auto [end, ec] = std::from_chars(text_.data() + pos_, text_.data() + text_.size(), value);
    if (ec != std::errc() || end == text_.data() + pos_)
      throw std::invalid_argument("a malformed entity number");
    pos_ = end - text_.data();
    return value;
  }

  double Number() {
    if (text_[pos_] == '+') ++pos_;
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text_.data() + pos_, text_.data() + text_.size(), value);
    if (ec != std::errc() || end == text_.data() + pos_)
      throw std::invalid_argument("a malformed number");
    pos_ = end - text_.data();
    return value;
  }

  std::string_view text_;
  std::size_t pos_;
  int line_;
};

}  // namespace

File::File(std::string text, std::string name) : text_(std::move(text)), name_(std::move(name)) {
  Cursor cursor(text_, 0, 1);
  while (!cursor.AtEnd()) {
    if (cursor.Peek() != '#') {  // the header's statements, section keywords
      const int line = cursor.line();
      try {
        cursor.SkipStatement();
      } catch (const std::invalid_argument& e) {
        throw InputError(name_, line, fmt::format("STEP statement: {}", e.what()));
      }
      continue;
    }
    Instance instance;
    instance.line = cursor.line();
    try {
      cursor.Advance();
      const std::string_view digits = cursor.Name();
      const auto [end, ec] =
          std::from_chars(digits.data(), digits.data() + digits.size(), instance.id);
      if (ec != std::errc() || end != digits.data() + digits.size())
        throw std::invalid_argument("a malformed entity number");
      if (cursor.Peek() != '=') throw std::invalid_argument("expected '=' after the entity number");
      cursor.Advance();
      instance.begin = cursor.pos();
      if (cursor.Peek() == '(') {  // a complex instance: (A(...) B(...))
        cursor.Advance();
        while (cursor.Peek() != ')') {
          const std::string_view type = cursor.Name();
          if (type.empty() || cursor.Peek() != '(')
            throw std::invalid_argument("a malformed complex entity");
          instance.types.push_back(Upper(type));
          cursor.SkipBalanced();
        }
        cursor.Advance();
      } else {
        const std::string_view type = cursor.Name();
        if (type.empty() || cursor.Peek() != '(')
          throw std::invalid_argument("expected an entity type and '('");
        instance.types.push_back(Upper(type));
        cursor.SkipBalanced();
      }
      instance.end = cursor.pos();
      if (cursor.Peek() != ';') throw std::invalid_argument("expected ';' after the entity");
      cursor.Advance();
    } catch (const std::invalid_argument& e) {
      throw InputError(name_, instance.line,
                       fmt::format("STEP entity #{}: {}", instance.id, e.what()));
    }
    if (!by_id_.emplace(instance.id, instances_.size()).second) {
      throw InputError(name_, instance.line,
                       fmt::format("STEP entity #{} is defined twice", instance.id));
    }
    instances_.push_back(std::move(instance));
  }
}

const Instance* File::Find(std::int64_t id) const {
  const auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : &instances_[it->second];
}

std::vector<const Instance*> File::OfType(std::string_view type) const {
  std::vector<const Instance*> out;
  for (const Instance& instance : instances_) {
    for (const std::string& t : instance.types) {
      if (t == type) {
        out.push_back(&instance);
        break;
      }
    }
  }
  return out;
}

std::vector<Record> File::Records(const Instance& instance) const {
  Cursor cursor(std::string_view(text_).substr(0, instance.end), instance.begin, instance.line);
  std::vector<Record> records;
  try {
    const bool complex = cursor.Peek() == '(';
    if (complex) cursor.Advance();
    while (!cursor.AtEnd() && cursor.Peek() != ')') {
      Record record;
      record.type = Upper(cursor.Name());
      record.params = cursor.ParseList();
      records.push_back(std::move(record));
      if (!complex) break;
    }
  } catch (const std::invalid_argument& e) {
    Fail(instance, e.what());
  }
  return records;
}

void File::Fail(const Instance& instance, const std::string& what) const {
  throw InputError(name_, instance.line,
                   fmt::format("STEP entity #{} ({}): {}", instance.id,
                               instance.types.empty() ? "?" : instance.types.front(), what));
}

const Record* FindRecord(std::span<const Record> records, std::string_view type) {
  for (const Record& r : records) {
    if (r.type == type) return &r;
  }
  return nullptr;
}

}  // namespace archimedes::io::part21
