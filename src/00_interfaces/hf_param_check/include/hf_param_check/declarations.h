// One C++ parameter mechanism for the hf nodes (ROS-free; the ROS adapters are ros_params.h and
// dynamic_params.h). A package declares each parameter once, bound to a member of its plain parameter struct:
//
//   hf_param_check::Declarations<ServoParams> d("hf_visual_servo");
//   d.add("gain_v", &ServoParams::gain_v, 1.5, Range::atLeast(0), "1/s, forward gain").live();
//   d.add("max_v", &ServoParams::max_v, 1.5, 0.0, 3.0, "m/s forward limit");        // closed range [0, 3]
//   d.add("max_acc", &P::limits, &Limits::max_acc, 1.2, Range::positive(), "m/s^2");  // a nested struct's member
//   d.add("mode", &P::mode, "safer", {{"safer", Mode::SAFER}, {"passthrough", Mode::PASSTHROUGH}}, "...");
//   d.check([](const P& p) { return p.a < p.b ? "" : "a must be below b"; });    // cross-parameter rule
//   P p = d.load(values, "/planner");    // strict: unknown key (did you mean ...?), type and range errors
//
// The same table gives the docs table (markdownRows, checked against docs/hf_*.md by a gtest), a YAML dump
// (yaml) and the live-tunable subset for dynamic_reconfigure (isLive, update; the generated .cfg header is
// checked against it by a gtest, see hf_param_check/README.md).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "hf_param_check/closest_key.h"

namespace hf_param_check {

// Every error of this mechanism (unknown key, wrong type, out of range, cross-parameter rule).
class ParamError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A value of a type the mechanism cannot bind (an XmlRpc struct, base64, a list of strings): named in errors.
struct Unsupported {
  std::string type_name;
  bool operator==(const Unsupported& o) const { return type_name == o.type_name; }
};
using DoubleList = std::vector<double>;
using Value = std::variant<bool, int, double, std::string, DoubleList, Unsupported>;
using ValueMap = std::map<std::string, Value>;

enum class Type { Bool, Int, Double, String, DoubleList };

// A number's allowed range: finite, within [min, max] (either bound may be open), or exactly 0 when
// zero_is_off ("0 (off) or in [0.5, 20]").
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;
  bool zero_is_off = false;

  static Range any() { return Range(); }
  static Range closed(double lo, double hi) { return make(lo, hi, false, false); }
  static Range atLeast(double lo) { return make(lo, kInf, false, false); }              // [lo, inf)
  static Range above(double lo) { return make(lo, kInf, true, false); }                 // (lo, inf)
  static Range atMost(double hi) { return make(-kInf, hi, false, false); }              // (-inf, hi]
  static Range openClosed(double lo, double hi) { return make(lo, hi, true, false); }   // (lo, hi]
  static Range open(double lo, double hi) { return make(lo, hi, true, true); }          // (lo, hi)
  static Range positive() { return above(0.0); }
  static Range nonNegative() { return atLeast(0.0); }
  // "0 (off) or in [lo, hi]"
  static Range offOrClosed(double lo, double hi) {
    Range r = closed(lo, hi);
    r.zero_is_off = true;
    return r;
  }

  bool contains(double x) const {
    if (!std::isfinite(x)) return false;
    if (zero_is_off && x == 0.0) return true;
    const bool lo_ok = min_open ? x > min : x >= min;
    const bool hi_ok = max_open ? x < max : x <= max;
    return lo_ok && hi_ok;
  }
  bool hasMin() const { return std::isfinite(min); }
  bool hasMax() const { return std::isfinite(max); }
  // "must be finite and > 0", "must be in [0.02, 0.5]", "must be 0 (off) or in [0.5, 20]".
  std::string describe() const {
    std::string s;
    if (hasMin() && hasMax())
      s = "in " + std::string(min_open ? "(" : "[") + fmt(min) + ", " + fmt(max) + (max_open ? ")" : "]");
    else if (hasMin())
      s = std::string(min_open ? "> " : ">= ") + fmt(min);
    else if (hasMax())
      s = std::string(max_open ? "< " : "<= ") + fmt(max);
    if (zero_is_off) return "must be 0 (off) or " + s;
    return s.empty() ? "must be finite" : (hasMin() && hasMax() ? "must be " + s : "must be finite and " + s);
  }
  static std::string fmt(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static Range make(double lo, double hi, bool lo_open, bool hi_open) { return Range{lo, hi, lo_open, hi_open}; }
};

inline const char* typeName(Type t) {
  switch (t) {
    case Type::Bool: return "bool";
    case Type::Int: return "int";
    case Type::Double: return "double";
    case Type::String: return "string";
    case Type::DoubleList: return "double[]";
  }
  return "?";
}

// The type of a value as errors name it ("double", "int", "struct", ...).
inline std::string typeOf(const Value& v) {
  switch (v.index()) {
    case 0: return "bool";
    case 1: return "int";
    case 2: return "double";
    case 3: return "string";
    case 4: return "double[]";
    default: return std::get<Unsupported>(v).type_name;
  }
}

// A value as the docs table and the error messages show it: 0.3 -> "0.3", 2.0 -> "2.0", "odom", [0.2, 0.0].
inline std::string formatValue(const Value& v) {
  auto num = [](double x) {
    std::string s = Range::fmt(x);
    if (std::isfinite(x) && s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
  };
  switch (v.index()) {
    case 0: return std::get<bool>(v) ? "true" : "false";
    case 1: return std::to_string(std::get<int>(v));
    case 2: return num(std::get<double>(v));
    case 3: return std::get<std::string>(v);
    case 4: {
      std::string s = "[";
      const auto& l = std::get<DoubleList>(v);
      for (std::size_t i = 0; i < l.size(); ++i) s += (i ? ", " : "") + num(l[i]);
      return s + "]";
    }
    default: return "<" + std::get<Unsupported>(v).type_name + ">";
  }
}

// One declared parameter (type-erased over the struct P).
template <class P>
struct Declaration {
  std::string name;
  Type type = Type::Double;
  Value default_value;
  Range range;                       // Int and Double (and each element of a DoubleList)
  std::size_t list_size = 0;         // DoubleList: required length (0 = any)
  std::vector<std::string> choices;  // String: allowed values (empty = any)
  std::string doc;
  bool tunable = false;              // safe to change on a running node (dynamic_reconfigure)
  std::function<void(P&, const Value&)> set;  // value already checked
  std::function<Value(const P&)> get;

  // Marks the parameter as safe to tune live (offered through dynamic_reconfigure): d.add(...).live().
  Declaration& live(bool on = true) {
    tunable = on;
    return *this;
  }
  // "must be ..." for the docs and errors; "" when any value of the type is accepted.
  std::string constraint() const {
    if (type == Type::Int) {  // "finite" goes without saying for an int
      std::string s = range.describe();
      const std::string f = "finite and ";
      const auto at = s.find(f);
      return at == std::string::npos ? s : s.erase(at, f.size());
    }
    if (type == Type::Double) return range.describe();
    if (type == Type::DoubleList) {
      std::string s = list_size ? "must be a list of " + std::to_string(list_size) + " numbers" : "";
      return s;
    }
    if (type == Type::String && !choices.empty()) {
      std::string s = "must be one of";
      for (const auto& c : choices) s += " '" + c + "'";
      return s;
    }
    return "";
  }
};

template <class T>
struct NoDeduceT {
  using type = T;
};
template <class T>
using NoDeduce = typename NoDeduceT<T>::type;  // a default's type follows the member's (1 for a double is fine)
template <class M>
using EnableIfNumber = std::enable_if_t<std::is_same<M, double>::value || std::is_same<M, int>::value>;

template <class P>
class Declarations {
 public:
  using Decl = Declaration<P>;
  // `owner` prefixes messages that have no namespace ("hf_visual_servo: ...").
  explicit Declarations(std::string owner = "") : owner_(std::move(owner)) {}

  // --- declaring -------------------------------------------------------------------------------------------
  // A number (double or int member), with a Range or a closed [lo, hi]:
  //   d.add("samples_v", &P::samples_v, 21, Range::closed(1, 201), "samples along v");
  //   d.add("max_v", &P::max_v, 0.6, 0.0, 2.0, "m/s");
  template <class M, class = EnableIfNumber<M>>
  Decl& add(const std::string& name, M P::*member, NoDeduce<M> def, Range range, const std::string& doc) {
    return addNumber<M>(name, [member](auto& p) -> auto& { return p.*member; }, def, range, doc);
  }
  template <class M, class = EnableIfNumber<M>>
  Decl& add(const std::string& name, M P::*member, NoDeduce<M> def, double lo, double hi, const std::string& doc) {
    return add(name, member, def, Range::closed(lo, hi), doc);
  }
  // A number or a bool of a nested struct: d.add("max_v", &P::limits, &Limits::max_v, 1.6, Range::positive(), "").
  template <class S, class M, class = EnableIfNumber<M>>
  Decl& add(const std::string& name, S P::*sub, M S::*member, NoDeduce<M> def, Range range, const std::string& doc) {
    return addNumber<M>(name, [sub, member](auto& p) -> auto& { return (p.*sub).*member; }, def, range, doc);
  }
  template <class S>
  Decl& add(const std::string& name, S P::*sub, bool S::*member, bool def, const std::string& doc) {
    return addBool(name, [sub, member](auto& p) -> auto& { return (p.*sub).*member; }, def, doc);
  }
  Decl& add(const std::string& name, bool P::*member, bool def, const std::string& doc) {
    return addBool(name, [member](auto& p) -> auto& { return p.*member; }, def, doc);
  }
  Decl& add(const std::string& name, std::string P::*member, const std::string& def, const std::string& doc,
            std::vector<std::string> choices = {}) {
    Decl& d = push(name, Type::String, def, doc);
    d.choices = std::move(choices);
    d.set = [member](P& p, const Value& v) { p.*member = std::get<std::string>(v); };
    d.get = [member](const P& p) -> Value { return p.*member; };
    return d;
  }
  // A string naming one of an enum's values: d.add("mode", &P::mode, "safer", {{"safer", M::A}, ...}, doc).
  template <class E, class = std::enable_if_t<std::is_enum<E>::value>>
  Decl& add(const std::string& name, E P::*member, const std::string& def,
            const std::vector<std::pair<std::string, E>>& choices, const std::string& doc) {
    Decl& d = push(name, Type::String, def, doc);
    for (const auto& c : choices) d.choices.push_back(c.first);
    d.set = [member, choices](P& p, const Value& v) {
      for (const auto& c : choices)
        if (c.first == std::get<std::string>(v)) p.*member = c.second;
    };
    d.get = [member, choices](const P& p) -> Value {
      for (const auto& c : choices)
        if (c.second == p.*member) return c.first;
      return std::string();
    };
    return d;
  }
  // A fixed-length list of numbers (std::array<double, N>) or a free-length one (std::vector<double>).
  template <std::size_t N>
  Decl& add(const std::string& name, std::array<double, N> P::*member, const std::array<double, N>& def,
            Range element_range, const std::string& doc) {
    Decl& d = push(name, Type::DoubleList, DoubleList(def.begin(), def.end()), doc);
    d.range = element_range;
    d.list_size = N;
    d.set = [member](P& p, const Value& v) {
      const auto& l = std::get<DoubleList>(v);
      std::copy(l.begin(), l.end(), (p.*member).begin());
    };
    d.get = [member](const P& p) -> Value { return DoubleList((p.*member).begin(), (p.*member).end()); };
    return d;
  }
  Decl& add(const std::string& name, DoubleList P::*member, const DoubleList& def, Range element_range,
            const std::string& doc) {
    Decl& d = push(name, Type::DoubleList, def, doc);
    d.range = element_range;
    d.set = [member](P& p, const Value& v) { p.*member = std::get<DoubleList>(v); };
    d.get = [member](const P& p) -> Value { return p.*member; };
    return d;
  }
  // A rule over several parameters, run after every load/update: returns "" or the error (without prefix).
  void check(std::function<std::string(const P&)> rule) { rules_.push_back(std::move(rule)); }

  // --- reading ---------------------------------------------------------------------------------------------
  const std::deque<Decl>& all() const { return decls_; }
  const Decl* find(const std::string& name) const {
    for (const auto& d : decls_)
      if (d.name == name) return &d;
    return nullptr;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& d : decls_) n.push_back(d.name);
    return n;
  }
  bool isLive(const std::string& name) const {
    const Decl* d = find(name);
    return d && d->tunable;
  }

  // The struct with every declared default applied over P{} (members not declared keep P's initialisers).
  P defaults() const {
    P p{};
    for (const auto& d : decls_) d.set(p, d.default_value);
    return p;
  }
  // Strict: `values` (e.g. a node's private namespace) over the defaults. `where` names the source in errors
  // ("/obstacle_map"). Throws ParamError.
  P load(const ValueMap& values, const std::string& where = "") const {
    P p = defaults();
    applyTo(p, values, where, false);
    return p;
  }
  // Changes of a running node (dynamic_reconfigure): `values` over `current`; all or nothing. With
  // live_only, a value for a parameter not declared live is an error.
  P update(const P& current, const ValueMap& values, const std::string& where = "", bool live_only = true) const {
    P p = current;
    applyTo(p, values, where, live_only);
    return p;
  }
  // Every declared parameter's current value.
  ValueMap toMap(const P& p) const {
    ValueMap m;
    for (const auto& d : decls_) m[d.name] = d.get(p);
    return m;
  }
  // Names whose value in `p` differs from the declared default (a gtest holds P{} to the declarations).
  std::vector<std::string> differencesFromDefaults(const P& p) const {
    std::vector<std::string> out;
    for (const auto& d : decls_)
      if (formatValue(d.get(p)) != formatValue(d.default_value)) out.push_back(d.name);
    return out;
  }

  // --- dumping ---------------------------------------------------------------------------------------------
  // Rows of the docs table `| node | parameter | type | default | meaning |` (docs/hf_*.md, collected into
  // docs/interfaces.md by docs/tools/merge_param_tables.py). The meaning is the doc string, then the
  // constraint and "live" for dynamic_reconfigure parameters.
  std::vector<std::string> markdownRows(const std::string& node) const {
    std::vector<std::string> rows;
    for (const auto& d : decls_) {
      std::string type = d.type == Type::DoubleList && d.list_size
                             ? "double[" + std::to_string(d.list_size) + "]"
                             : typeName(d.type);
      std::string meaning = d.doc;
      const std::string c = d.constraint();
      if (!c.empty() && c != "must be finite") meaning += " (" + c + ")";
      if (d.tunable) meaning += "; live";
      rows.push_back("| " + node + " | `" + d.name + "` | " + type + " | `" + formatValue(d.default_value) +
                     "` | " + escapeBars(meaning) + " |");
    }
    return rows;
  }
  // `name: default  # doc` lines, a starting point for a launch file's YAML.
  std::string yaml() const {
    std::ostringstream o;
    for (const auto& d : decls_) {
      const std::string v = formatValue(d.default_value);
      o << d.name << ": " << (d.type == Type::String ? "'" + v + "'" : v) << "  # " << d.doc << "\n";
    }
    return o.str();
  }

 private:
  static std::string escapeBars(const std::string& s) {
    std::string out;
    for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  }
  std::string prefix(const std::string& where) const {
    const std::string& w = where.empty() ? owner_ : where;
    return w.empty() ? "" : w + ": ";
  }
  Decl& push(const std::string& name, Type type, Value def, const std::string& doc) {
    if (find(name)) throw std::logic_error("hf_param_check: parameter '" + name + "' declared twice");
    decls_.emplace_back();
    Decl& d = decls_.back();
    d.name = name;
    d.type = type;
    d.default_value = std::move(def);
    d.doc = doc;
    return d;
  }
  // `accessor` is a generic lambda giving the member of a P& or a const P&.
  template <class F>
  Decl& addBool(const std::string& name, F accessor, bool def, const std::string& doc) {
    Decl& d = push(name, Type::Bool, def, doc);
    d.set = [accessor](P& p, const Value& v) { accessor(p) = std::get<bool>(v); };
    d.get = [accessor](const P& p) -> Value { return accessor(p); };
    return d;
  }
  template <class M, class F>
  Decl& addNumber(const std::string& name, F accessor, M def, Range range, const std::string& doc) {
    Decl& d = push(name, std::is_same<M, int>::value ? Type::Int : Type::Double, def, doc);
    d.range = range;
    d.set = [accessor](P& p, const Value& v) {
      accessor(p) = std::holds_alternative<int>(v) ? static_cast<M>(std::get<int>(v))
                                                   : static_cast<M>(std::get<double>(v));
    };
    d.get = [accessor](const P& p) -> Value { return accessor(p); };
    return d;
  }
  // Why `v` does not fit `d`: a wrong type, or a value out of its range / choices / length ("" = fits).
  // An int where a double is declared is converted in place.
  struct Problem {
    bool wrong_type = false;
    std::string text;
  };
  static Problem wrongType(const Decl& d, const Value& v) {
    const std::string want = d.type == Type::DoubleList ? "a list of numbers" : typeName(d.type);
    return {true, "must be " + want + ", got " + typeOf(v)};
  }
  static Problem problem(const Decl& d, Value& v) {
    const bool is_int = std::holds_alternative<int>(v), is_double = std::holds_alternative<double>(v);
    switch (d.type) {
      case Type::Bool:
        if (!std::holds_alternative<bool>(v)) return wrongType(d, v);
        return {};
      case Type::Int:
        if (!is_int) return wrongType(d, v);
        return {false, d.range.contains(std::get<int>(v)) ? "" : d.constraint()};
      case Type::Double:
        if (!is_int && !is_double) return wrongType(d, v);
        if (is_int) v = static_cast<double>(std::get<int>(v));
        return {false, d.range.contains(std::get<double>(v)) ? "" : d.range.describe()};
      case Type::String:
        if (!std::holds_alternative<std::string>(v)) return wrongType(d, v);
        if (!d.choices.empty() &&
            std::find(d.choices.begin(), d.choices.end(), std::get<std::string>(v)) == d.choices.end())
          return {false, d.constraint()};
        return {};
      case Type::DoubleList: {
        if (!std::holds_alternative<DoubleList>(v)) return wrongType(d, v);
        const auto& l = std::get<DoubleList>(v);
        if (d.list_size && l.size() != d.list_size)
          return {false, "must be a list of " + std::to_string(d.list_size) + " numbers, got " +
                             std::to_string(l.size())};
        for (double x : l)
          if (!d.range.contains(x)) return {false, "each element " + d.range.describe()};
        return {};
      }
    }
    return {};
  }
  void applyTo(P& p, const ValueMap& values, const std::string& where, bool live_only) const {
    const std::string pre = prefix(where);
    std::vector<std::string> unknown;
    for (const auto& kv : values)
      if (!find(kv.first)) unknown.push_back(kv.first);
    if (!unknown.empty()) {
      std::string msg = pre + "unknown parameter(s): ";
      const std::vector<std::string> known = names();
      for (std::size_t i = 0; i < unknown.size(); ++i) {
        msg += (i ? ", " : "") + unknown[i];
        const std::string best = closestKey(unknown[i], known);
        if (!best.empty()) msg += " (did you mean '" + best + "'?)";
      }
      std::vector<std::string> sorted = known;
      std::sort(sorted.begin(), sorted.end());
      msg += "; known:";
      for (const auto& k : sorted) msg += " " + k;
      throw ParamError(msg);
    }
    for (const auto& d : decls_) {
      auto it = values.find(d.name);
      if (it == values.end()) continue;
      if (live_only && !d.tunable && formatValue(it->second) != formatValue(d.get(p)))
        throw ParamError(pre + d.name + " cannot be changed while the node runs (restart it with the new value)");
      Value v = it->second;
      const Problem err = problem(d, v);
      if (err.wrong_type) throw ParamError(pre + d.name + " " + err.text);
      if (!err.text.empty())
        throw ParamError(pre + d.name + "=" + formatValue(it->second) + " is invalid (" + err.text + ")");
      d.set(p, v);
    }
    for (const auto& rule : rules_) {
      const std::string err = rule(p);
      if (!err.empty()) throw ParamError(pre + err);
    }
  }

  std::string owner_;
  std::deque<Decl> decls_;  // a deque: add() returns references that later add() calls keep valid
  std::vector<std::function<std::string(const P&)>> rules_;
};

}  // namespace hf_param_check
