// dynamic_reconfigure on top of Declarations<P>: the generated <pkg>/<Name>Config (from cfg/<Name>.cfg) carries
// only the parameters declared live(), under the same names; a change is validated by the same table (range,
// cross-parameter rules) and either applied as a whole or rejected (the server is set back to the current
// values and the error is logged). cfgDrift() is what the packages' gtests use so that a .cfg cannot drift
// from the declarations (names, types, defaults, min, max).
//
//   hf_param_check::DynamicParams<ServoParams, hf_visual_servo::ServoGainsConfig> dyn(
//       declarations(), pnh, params, [this](const ServoParams& p) { servo_->setParams(p); });
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/server.h>  // boost::recursive_mutex too
#include <ros/console.h>
#include <ros/node_handle.h>

#include "hf_param_check/declarations.h"

namespace hf_param_check {

// The values of a generated Config (all of its parameters), as a ValueMap.
template <class Config>
ValueMap configToMap(const Config& c) {
  dynamic_reconfigure::Config msg;
  c.__toMessage__(msg);
  ValueMap m;
  for (const auto& b : msg.bools) m[b.name] = static_cast<bool>(b.value);
  for (const auto& i : msg.ints) m[i.name] = static_cast<int>(i.value);
  for (const auto& d : msg.doubles) m[d.name] = d.value;
  for (const auto& s : msg.strs) m[s.name] = s.value;
  return m;
}

namespace detail {
// The entries of `in` (one typed list of a dynamic_reconfigure::Config) that `values` holds with type T.
template <class T, class List>
void copyMatching(const List& in, const ValueMap& values, List& out) {
  for (const auto& p : in) {
    auto it = values.find(p.name);
    if (it == values.end() || !std::holds_alternative<T>(it->second)) continue;
    typename List::value_type x;
    x.name = p.name;
    x.value = std::get<T>(it->second);
    out.push_back(x);
  }
}
}  // namespace detail

// `c` with the Config's parameters set from `values` (names the Config lacks are ignored).
template <class Config>
Config mapToConfig(Config c, const ValueMap& values) {
  dynamic_reconfigure::Config in, out;
  c.__toMessage__(in);
  detail::copyMatching<bool>(in.bools, values, out.bools);
  detail::copyMatching<int>(in.ints, values, out.ints);
  detail::copyMatching<double>(in.doubles, values, out.doubles);
  detail::copyMatching<std::string>(in.strs, values, out.strs);
  c.__fromMessage__(out);
  return c;
}

// Where the Config generated from a .cfg disagrees with the declarations; empty when it agrees. Every Config
// parameter must be declared and live with the same type, default and (finite, for the sliders) range; every
// live declaration must be in the Config. An open bound (> 0) matches the same cfg min (the table rejects 0).
template <class P, class Config>
std::vector<std::string> cfgDrift(const Declarations<P>& decl) {
  std::vector<std::string> out;
  const ValueMap def = configToMap(Config::__getDefault__());
  const ValueMap lo = configToMap(Config::__getMin__());
  const ValueMap hi = configToMap(Config::__getMax__());
  for (const auto& kv : def) {
    const std::string& name = kv.first;
    const Declaration<P>* d = decl.find(name);
    if (!d) {
      out.push_back(name + ": in the .cfg but not declared");
      continue;
    }
    if (!d->tunable) out.push_back(name + ": in the .cfg but not declared live()");
    if (typeOf(kv.second) != typeName(d->type)) {
      out.push_back(name + ": .cfg type " + typeOf(kv.second) + ", declared " + typeName(d->type));
      continue;
    }
    if (formatValue(kv.second) != formatValue(d->default_value))
      out.push_back(name + ": .cfg default " + formatValue(kv.second) + ", declared " +
                    formatValue(d->default_value));
    if (d->type != Type::Int && d->type != Type::Double) continue;
    auto num = [](const Value& v) {
      return std::holds_alternative<int>(v) ? static_cast<double>(std::get<int>(v)) : std::get<double>(v);
    };
    const double want_lo = d->range.zero_is_off ? std::min(0.0, d->range.min) : d->range.min;
    if (!std::isfinite(want_lo) || !std::isfinite(d->range.max))
      out.push_back(name + ": live numbers need a finite declared range (the .cfg slider)");
    if (num(lo.at(name)) != want_lo)
      out.push_back(name + ": .cfg min " + Range::fmt(num(lo.at(name))) + ", declared " + Range::fmt(want_lo));
    if (num(hi.at(name)) != d->range.max)
      out.push_back(name + ": .cfg max " + Range::fmt(num(hi.at(name))) + ", declared " +
                    Range::fmt(d->range.max));
  }
  for (const auto& d : decl.all())
    if (d.tunable && !def.count(d.name)) out.push_back(d.name + ": declared live() but missing from the .cfg");
  return out;
}

template <class P, class Config>
class DynamicParams {
 public:
  using OnChange = std::function<void(const P&)>;
  using Adjust = std::function<P(const P&)>;

  // Starts the dynamic_reconfigure server in pnh's namespace with the (already loaded) `current` values;
  // on_change gets every accepted change. adjust (optional) shapes a valid change before it takes effect, e.g.
  // caps limits at the robot's; the server then shows the values in effect, not the ones asked for.
  DynamicParams(const Declarations<P>& decl, const ros::NodeHandle& pnh, const P& current, OnChange on_change,
                Adjust adjust = nullptr)
      : decl_(decl), where_(pnh.getNamespace()), current_(current), on_change_(std::move(on_change)),
        adjust_(std::move(adjust)), server_(mutex_, pnh) {
    server_.updateConfig(mapToConfig(Config::__getDefault__(), decl_.toMap(current_)));
    server_.setCallback([this](Config& c, uint32_t) { onReconfigure(c); });
  }
  const P& current() const { return current_; }

 private:
  void onReconfigure(Config& c) {
    try {
      P next = decl_.update(current_, configToMap(c), where_);
      if (adjust_) next = adjust_(next);
      const ValueMap before = decl_.toMap(current_), after = decl_.toMap(next);
      c = mapToConfig(c, after);  // the server publishes what is in effect
      std::string changed;
      for (const auto& kv : after)
        if (!(before.at(kv.first) == kv.second)) changed += " " + kv.first + "=" + formatValue(kv.second);
      if (changed.empty()) return;  // e.g. the server's first call
      current_ = next;
      on_change_(current_);
      ROS_INFO("%s: dynamic_reconfigure:%s", where_.c_str(), changed.c_str());
    } catch (const ParamError& e) {
      ROS_ERROR("dynamic_reconfigure change rejected: %s", e.what());
      c = mapToConfig(c, decl_.toMap(current_));  // the server publishes what is in effect
    }
  }

  const Declarations<P>& decl_;
  std::string where_;
  P current_;
  OnChange on_change_;
  Adjust adjust_;
  boost::recursive_mutex mutex_;
  dynamic_reconfigure::Server<Config> server_;
};

}  // namespace hf_param_check
