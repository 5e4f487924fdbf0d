// The campaign expressions (campaign.hpp): a recursive-descent parser to a tree, evaluated in
// double precision in a fixed order (left to right), so a point's values are the same on
// every machine that has IEEE doubles.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "tandem/scenario/campaign.hpp"

namespace tandem::scenario {

struct Expression::Node {
  enum Kind { Number, Name, Unary, Binary, Call } kind = Number;
  double number = 0;
  std::string name;  // Name, Call (function), Unary/Binary (operator)
  std::vector<std::shared_ptr<const Node>> args;
};

namespace {
using NodeP = std::shared_ptr<const Expression::Node>;
using N = Expression::Node;

struct Function {
  std::size_t arity;
  std::function<double(const std::vector<double>&)> f;
};
const std::map<std::string, Function>& functions() {
  static const std::map<std::string, Function> f = {
      {"sqrt", {1, [](const auto& a) { return std::sqrt(a[0]); }}},
      {"abs", {1, [](const auto& a) { return std::fabs(a[0]); }}},
      {"exp", {1, [](const auto& a) { return std::exp(a[0]); }}},
      {"log", {1, [](const auto& a) { return std::log(a[0]); }}},
      {"sin", {1, [](const auto& a) { return std::sin(a[0]); }}},
      {"cos", {1, [](const auto& a) { return std::cos(a[0]); }}},
      {"tan", {1, [](const auto& a) { return std::tan(a[0]); }}},
      {"floor", {1, [](const auto& a) { return std::floor(a[0]); }}},
      {"isnan", {1, [](const auto& a) { return std::isnan(a[0]) ? 1.0 : 0.0; }}},
      {"atan2", {2, [](const auto& a) { return std::atan2(a[0], a[1]); }}},
      {"hypot", {2, [](const auto& a) { return std::hypot(a[0], a[1]); }}},
      {"pow", {2, [](const auto& a) { return std::pow(a[0], a[1]); }}},
      {"min", {2, [](const auto& a) { return std::min(a[0], a[1]); }}},
      {"max", {2, [](const auto& a) { return std::max(a[0], a[1]); }}},
  };
  return f;
}

class Parser {
 public:
  Parser(const std::string& t, const std::vector<std::string>& names) : t_(t), names_(names) {}
  NodeP parse() {
    NodeP n = parse_or();
    skip();
    if (i_ != t_.size()) fail("unexpected '" + t_.substr(i_, 1) + "'");
    return n;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument("expression \"" + t_ + "\" at character " + std::to_string(i_ + 1) + ": " + what);
  }
  void skip() {
    while (i_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[i_]))) ++i_;
  }
  bool eat(const std::string& op) {
    skip();
    if (t_.compare(i_, op.size(), op) != 0) return false;
    // "<" must not take the first character of "<=", "!" not that of "!=".
    if ((op == "<" || op == ">" || op == "!") && i_ + 1 < t_.size() && t_[i_ + 1] == '=') return false;
    i_ += op.size();
    return true;
  }
  static NodeP bin(const std::string& op, NodeP a, NodeP b) {
    auto n = std::make_shared<N>();
    n->kind = N::Binary;
    n->name = op;
    n->args = {std::move(a), std::move(b)};
    return n;
  }
  NodeP parse_or() {
    NodeP a = parse_and();
    while (eat("||")) a = bin("||", a, parse_and());
    return a;
  }
  NodeP parse_and() {
    NodeP a = parse_cmp();
    while (eat("&&")) a = bin("&&", a, parse_cmp());
    return a;
  }
  NodeP parse_cmp() {
    NodeP a = parse_add();
    for (const char* op : {"<=", ">=", "==", "!=", "<", ">"})
      if (eat(op)) return bin(op, a, parse_add());
    return a;
  }
  NodeP parse_add() {
    NodeP a = parse_mul();
    for (;;) {
      if (eat("+")) a = bin("+", a, parse_mul());
      else if (eat("-")) a = bin("-", a, parse_mul());
      else return a;
    }
  }
  NodeP parse_mul() {
    NodeP a = parse_unary();
    for (;;) {
      if (eat("*")) a = bin("*", a, parse_unary());
      else if (eat("/")) a = bin("/", a, parse_unary());
      else return a;
    }
  }
  NodeP parse_unary() {
    for (const char* op : {"-", "!"}) {
      if (eat(op)) {
        auto n = std::make_shared<N>();
        n->kind = N::Unary;
        n->name = op;
        n->args = {parse_unary()};
        return n;
      }
    }
    NodeP a = parse_atom();
    if (eat("^")) return bin("^", a, parse_unary());  // right-associative, binds tighter than unary minus on its left
    return a;
  }
  NodeP parse_atom() {
    skip();
    if (i_ >= t_.size()) fail("expected a number, a name or '('");
    const char ch = t_[i_];
    if (ch == '(') {
      ++i_;
      NodeP n = parse_or();
      if (!eat(")")) fail("expected ')'");
      return n;
    }
    if (std::isdigit(static_cast<unsigned char>(ch)) || ch == '.') {
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(t_.substr(i_), &used);
      } catch (...) {
        fail("bad number");
      }
      i_ += used;
      auto n = std::make_shared<N>();
      n->number = v;
      return n;
    }
    if (std::isalpha(static_cast<unsigned char>(ch)) || ch == '_') {
      const std::size_t s = i_;
      while (i_ < t_.size() && (std::isalnum(static_cast<unsigned char>(t_[i_])) || t_[i_] == '_')) ++i_;
      const std::string id = t_.substr(s, i_ - s);
      if (eat("(")) {
        const auto f = functions().find(id);
        if (f == functions().end()) {
          i_ = s;
          fail("unknown function '" + id + "'");
        }
        auto n = std::make_shared<N>();
        n->kind = N::Call;
        n->name = id;
        if (!eat(")")) {
          do n->args.push_back(parse_or());
          while (eat(","));
          if (!eat(")")) fail("expected ')' or ','");
        }
        if (n->args.size() != f->second.arity)
          fail(id + "() takes " + std::to_string(f->second.arity) + " argument(s)");
        return n;
      }
      auto n = std::make_shared<N>();
      if (id == "pi") {
        n->number = M_PI;
        return n;
      }
      if (std::find(names_.begin(), names_.end(), id) == names_.end()) {
        i_ = s;
        std::string known;
        for (const auto& k : names_) known += (known.empty() ? "" : ", ") + k;
        fail("unknown name '" + id + "' (known here: " + (known.empty() ? "none" : known) + ")");
      }
      n->kind = N::Name;
      n->name = id;
      return n;
    }
    fail("expected a number, a name or '('");
  }

  const std::string& t_;
  const std::vector<std::string>& names_;
  std::size_t i_ = 0;
};

double eval_node(const N& n, const std::map<std::string, double>& vars) {
  switch (n.kind) {
    case N::Number:
      return n.number;
    case N::Name: {
      const auto it = vars.find(n.name);
      return it == vars.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
    }
    case N::Unary: {
      const double a = eval_node(*n.args[0], vars);
      return n.name == "-" ? -a : (a == 0.0 ? 1.0 : 0.0);
    }
    case N::Call: {
      std::vector<double> a;
      for (const auto& x : n.args) a.push_back(eval_node(*x, vars));
      return functions().at(n.name).f(a);
    }
    case N::Binary: {
      const double a = eval_node(*n.args[0], vars), b = eval_node(*n.args[1], vars);
      const std::string& o = n.name;
      if (o == "+") return a + b;
      if (o == "-") return a - b;
      if (o == "*") return a * b;
      if (o == "/") return a / b;
      if (o == "^") return std::pow(a, b);
      if (o == "<") return a < b;
      if (o == "<=") return a <= b;
      if (o == ">") return a > b;
      if (o == ">=") return a >= b;
      if (o == "==") return a == b;
      if (o == "!=") return a != b;
      if (o == "&&") return (a != 0.0 && b != 0.0) ? 1.0 : 0.0;
      if (o == "||") return (a != 0.0 || b != 0.0) ? 1.0 : 0.0;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

Expression Expression::parse(const std::string& text, const std::vector<std::string>& names) {
  Expression e;
  e.text_ = text;
  e.root_ = Parser(text, names).parse();
  return e;
}

double Expression::eval(const std::map<std::string, double>& vars) const { return eval_node(*root_, vars); }

}  // namespace tandem::scenario
