#include "stl/formula.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <functional>

namespace dasr::stl {

const std::vector<Signal>& Signals() {
  static const std::vector<Signal> signals = {
      {"ee_position_error_m", "m", &MetricSamples::ee_position_error_m},
      {"ee_attitude_error_deg", "deg", &MetricSamples::ee_attitude_error_deg},
      {"base_position_error_m", "m", &MetricSamples::base_position_error_m},
      {"base_attitude_error_deg", "deg", &MetricSamples::base_attitude_error_deg},
      {"joint_rate_rad_s", "rad/s", &MetricSamples::joint_rate_rad_s},
      {"wheel_speed_rad_s", "rad/s", &MetricSamples::wheel_speed_rad_s},
      {"joint_rate_error_rad_s", "rad/s", &MetricSamples::joint_rate_error_rad_s},
      {"sigma_min_Jm", "1", &MetricSamples::sigma_min_Jm},
      {"sigma_min_JTwb", "kg m", &MetricSamples::sigma_min_JTwb},
      {"momentum_residual_Ns", "N s, N m s", &MetricSamples::momentum_residual_Ns},
      {"body_momentum_Ns", "N s", &MetricSamples::body_momentum_Ns},
  };
  return signals;
}

double Anchors::Resolve(const TimeBound& b) const {
  switch (b.anchor) {
    case TimeBound::Anchor::kZero: return b.offset;
    case TimeBound::Anchor::kPulse: return pulse + b.offset;
    case TimeBound::Anchor::kPulseEnd: return pulse_end + b.offset;
    case TimeBound::Anchor::kPathEnd: return path_end + b.offset;
    case TimeBound::Anchor::kEnd: return end + b.offset;
  }
  return b.offset;
}

namespace {

// Recursive descent over the text, one character cursor; every error names the position.
class Parser {
 public:
  explicit Parser(const std::string& text) : s_(text) {}

  std::unique_ptr<Node> Whole() {
    std::unique_ptr<Node> f = Implies();
    Skip();
    if (i_ != s_.size()) throw ParseError(fmt::format("unexpected '{}'", s_.substr(i_, 12)), i_);
    return f;
  }

 private:
  void Skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool Symbol(const char* sym) {
    Skip();
    const std::string_view v(sym);
    if (s_.compare(i_, v.size(), v) != 0) return false;
    i_ += v.size();
    return true;
  }
  void Expect(const char* sym) {
    const std::size_t at = (Skip(), i_);
    if (!Symbol(sym)) throw ParseError(fmt::format("expected '{}'", sym), at);
  }
  // The identifier at the cursor, without consuming it ("" if none).
  std::string PeekWord() {
    Skip();
    std::size_t j = i_;
    while (j < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[j])) || s_[j] == '_')) ++j;
    return s_.substr(i_, j - i_);
  }
  bool Keyword(const char* word) {
    if (PeekWord() != word) return false;
    i_ += std::string_view(word).size();
    return true;
  }
  double Number() {
    Skip();
    const char* begin = s_.c_str() + i_;
    char* end = nullptr;
    const double x = std::strtod(begin, &end);
    if (end == begin || !std::isfinite(x)) throw ParseError("expected a number", i_);
    i_ += static_cast<std::size_t>(end - begin);
    return x;
  }
  static std::unique_ptr<Node> Make(Node::Kind kind, std::unique_ptr<Node> a, std::unique_ptr<Node> b = nullptr) {
    auto n = std::make_unique<Node>();
    n->kind = kind;
    n->children.push_back(std::move(a));
    if (b) n->children.push_back(std::move(b));
    return n;
  }

  // Counts the nesting of the recursive rules, so that deep nesting is an error, not a stack overflow.
  struct Nested {
    explicit Nested(Parser* p) : p_(p) {
      if (++p_->depth_ > kMaxDepth) throw ParseError(fmt::format("nested more than {} deep", kMaxDepth), p_->i_);
    }
    ~Nested() { --p_->depth_; }
    Parser* p_;
  };
  static constexpr int kMaxDepth = 100;

  std::unique_ptr<Node> Implies() {
    const Nested nested(this);
    std::unique_ptr<Node> left = Or();
    if (Symbol("->")) return Make(Node::Kind::kImplies, std::move(left), Implies());
    return left;
  }
  std::unique_ptr<Node> Or() {
    std::unique_ptr<Node> left = And();
    while (Keyword("or")) left = Make(Node::Kind::kOr, std::move(left), And());
    return left;
  }
  std::unique_ptr<Node> And() {
    std::unique_ptr<Node> left = Until();
    while (Keyword("and")) left = Make(Node::Kind::kAnd, std::move(left), Until());
    return left;
  }
  std::unique_ptr<Node> Until() {
    std::unique_ptr<Node> left = Unary();
    if (!Keyword("until")) return left;
    auto n = Make(Node::Kind::kUntil, std::move(left));
    Window(n.get());
    n->children.push_back(Unary());
    return n;
  }
  std::unique_ptr<Node> Unary() {
    const Nested nested(this);
    if (Keyword("not")) return Make(Node::Kind::kNot, Unary());
    for (auto [word, kind] : {std::pair{"always", Node::Kind::kAlways}, std::pair{"eventually", Node::Kind::kEventually}}) {
      if (!Keyword(word)) continue;
      auto n = std::make_unique<Node>();
      n->kind = kind;
      Window(n.get());
      n->children.push_back(Unary());
      return n;
    }
    if (Symbol("(")) {
      std::unique_ptr<Node> f = Implies();
      Expect(")");
      return f;
    }
    return Atom();
  }
  void Window(Node* n) {
    Expect("[");
    const std::size_t a_at = (Skip(), i_);
    n->a = Time();
    Expect(",");
    const std::size_t at = (Skip(), i_);
    n->b = Time();
    Expect("]");
    if (n->a.anchor == n->b.anchor && n->b.offset < n->a.offset) {
      throw ParseError(fmt::format("the window ends ({}) before it starts ({})", n->b.offset, n->a.offset), at);
    }
    if (n->a.anchor == TimeBound::Anchor::kZero && n->a.offset < 0.0) {
      throw ParseError("a window starts at a time >= 0 (the future of the evaluation time)", a_at);
    }
  }
  TimeBound Time() {
    static const std::vector<std::pair<const char*, TimeBound::Anchor>> anchors = {
        {"t_pulse_end", TimeBound::Anchor::kPulseEnd}, {"t_pulse", TimeBound::Anchor::kPulse},
        {"t_path_end", TimeBound::Anchor::kPathEnd}, {"t_end", TimeBound::Anchor::kEnd}};
    const std::string word = PeekWord();
    TimeBound t;
    if (word.empty() || std::isdigit(static_cast<unsigned char>(word[0]))) {
      t.offset = Number();
      return t;
    }
    bool found = false;
    for (const auto& [name, anchor] : anchors) {
      if (word == name) t.anchor = anchor, found = true;
    }
    if (!found) throw ParseError(fmt::format("unknown time '{}' (a number [s], or t_pulse, t_pulse_end, t_path_end, t_end)", word), i_);
    i_ += word.size();
    if (Symbol("+")) t.offset = Number();
    else if (Symbol("-")) t.offset = -Number();
    return t;
  }
  std::unique_ptr<Node> Atom() {
    auto n = std::make_unique<Node>();
    n->log = Keyword("log");
    if (n->log) Expect("(");
    const std::size_t at = (Skip(), i_);
    const std::string name = PeekWord();
    if (name.empty()) throw ParseError("expected a signal, 'not', 'always', 'eventually' or '('", at);
    const std::vector<Signal>& signals = Signals();
    for (std::size_t k = 0; k < signals.size(); ++k) {
      if (name == signals[k].name) n->signal = static_cast<int>(k);
    }
    if (n->signal < 0) {
      std::vector<std::string> known;
      for (const Signal& s : signals) known.emplace_back(s.name);
      throw ParseError(fmt::format("no signal '{}' (known: {})", name, fmt::join(known, ", ")), at);
    }
    i_ += name.size();
    if (n->log) Expect(")");
    const std::size_t op_at = (Skip(), i_);
    if (Symbol("<=") || Symbol("<")) n->below = true;
    else if (Symbol(">=") || Symbol(">")) n->below = false;
    else throw ParseError("expected <, <=, > or >=", op_at);
    n->threshold = Number();
    return n;
  }

  const std::string& s_;
  std::size_t i_ = 0;
  int depth_ = 0;
};

bool AnyNode(const Node& n, const std::function<bool(const Node&)>& test) {
  if (test(n)) return true;
  for (const auto& c : n.children) {
    if (AnyNode(*c, test)) return true;
  }
  return false;
}

}  // namespace

Formula Formula::Parse(const std::string& text) {
  Formula f;
  f.root_ = Parser(text).Whole();
  f.text_ = text;
  return f;
}

bool Formula::Reads(const std::string& name) const {
  return AnyNode(*root_, [&](const Node& n) { return n.kind == Node::Kind::kAtom && name == Signals()[n.signal].name; });
}

bool Formula::UsesPulse() const {
  auto pulse = [](const TimeBound& b) { return b.anchor == TimeBound::Anchor::kPulse || b.anchor == TimeBound::Anchor::kPulseEnd; };
  return AnyNode(*root_, [&](const Node& n) { return n.kind != Node::Kind::kAtom && (pulse(n.a) || pulse(n.b)); });
}

}  // namespace dasr::stl
