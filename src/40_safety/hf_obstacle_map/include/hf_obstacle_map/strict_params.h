// Strict private-parameter reader for C++ nodes (the C++ counterpart of hf_common.params): every parameter
// is read once at start through get(); finish() throws when a private parameter was never asked for (a
// misspelled key), naming the closest known key. Wrong types are errors too (an int is accepted as double).
#pragma once

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <hf_param_check/closest_key.h>
#include <ros/ros.h>
#include <XmlRpcValue.h>

namespace hf_obstacle_map {

class StrictParams {
 public:
  explicit StrictParams(const ros::NodeHandle& private_nh) : ns_(private_nh.getNamespace()) {
    XmlRpc::XmlRpcValue all;
    if (private_nh.getParam(ns_, all) && all.getType() == XmlRpc::XmlRpcValue::TypeStruct)
      for (auto it = all.begin(); it != all.end(); ++it) values_[it->first] = it->second;
  }

  double getDouble(const std::string& key, double def) {
    known_.insert(key);
    auto it = values_.find(key);
    if (it == values_.end()) return def;
    if (it->second.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(it->second);
    if (it->second.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(it->second);
    throw std::invalid_argument(ns_ + "/" + key + " must be a number");
  }
  int getInt(const std::string& key, int def) {
    known_.insert(key);
    auto it = values_.find(key);
    if (it == values_.end()) return def;
    if (it->second.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(it->second);
    throw std::invalid_argument(ns_ + "/" + key + " must be an integer");
  }
  bool getBool(const std::string& key, bool def) {
    known_.insert(key);
    auto it = values_.find(key);
    if (it == values_.end()) return def;
    if (it->second.getType() == XmlRpc::XmlRpcValue::TypeBoolean) return static_cast<bool>(it->second);
    throw std::invalid_argument(ns_ + "/" + key + " must be true or false");
  }
  std::string getString(const std::string& key, const std::string& def) {
    known_.insert(key);
    auto it = values_.find(key);
    if (it == values_.end()) return def;
    if (it->second.getType() == XmlRpc::XmlRpcValue::TypeString) return static_cast<std::string>(it->second);
    throw std::invalid_argument(ns_ + "/" + key + " must be a string");
  }
  std::vector<double> getDoubleList(const std::string& key, const std::vector<double>& def) {
    known_.insert(key);
    auto it = values_.find(key);
    if (it == values_.end()) return def;
    XmlRpc::XmlRpcValue& v = it->second;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeArray)
      throw std::invalid_argument(ns_ + "/" + key + " must be a list of numbers");
    std::vector<double> out;
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() == XmlRpc::XmlRpcValue::TypeDouble) out.push_back(static_cast<double>(v[i]));
      else if (v[i].getType() == XmlRpc::XmlRpcValue::TypeInt) out.push_back(static_cast<int>(v[i]));
      else throw std::invalid_argument(ns_ + "/" + key + " must be a list of numbers");
    }
    return out;
  }

  // Throws std::invalid_argument listing unknown keys and the closest known one for each.
  void finish() const {
    std::ostringstream err;
    bool bad = false;
    for (const auto& kv : values_) {
      if (known_.count(kv.first)) continue;
      const std::string best = hf_param_check::closestKey(kv.first, known_);
      err << (bad ? ", " : "") << kv.first;
      if (!best.empty()) err << " (did you mean '" << best << "'?)";
      bad = true;
    }
    if (bad) {
      std::ostringstream all;
      for (const auto& k : known_) all << " " << k;
      throw std::invalid_argument(ns_ + ": unknown parameter(s): " + err.str() + "; known:" + all.str());
    }
  }

 private:
  std::string ns_;
  std::map<std::string, XmlRpc::XmlRpcValue> values_;
  std::set<std::string> known_;
};

}  // namespace hf_obstacle_map
