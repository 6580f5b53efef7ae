// The thin ROS adapter of hf_param_check: a node's private namespace (an XmlRpc struct) -> ValueMap ->
// Declarations<P>::load. Strictness, types, ranges and messages are the ROS-free table's (declarations.h).
//
//   const P p = hf_param_check::loadPrivate(declarations(), pnh);   // throws ParamError naming pnh's namespace
//
// and, in main() before ros::init, `--print-params` / `--write-docs FILE` for the docs table (README.md):
//   if (const int rc = hf_param_check::printParamsIfAsked(argc, argv, declarations(), "servo_node"); rc >= 0)
//     return rc;
#pragma once

#include <fstream>
#include <iostream>
#include <string>

#include <XmlRpcValue.h>
#include <ros/node_handle.h>

#include "hf_param_check/declarations.h"
#include "hf_param_check/docs_table.h"

namespace hf_param_check {

// One XmlRpc value -> Value (ints stay ints; a list of numbers -> DoubleList; anything else -> Unsupported).
inline Value fromXmlRpc(XmlRpc::XmlRpcValue& v) {
  using X = XmlRpc::XmlRpcValue;
  switch (v.getType()) {
    case X::TypeBoolean: return static_cast<bool>(v);
    case X::TypeInt: return static_cast<int>(v);
    case X::TypeDouble: return static_cast<double>(v);
    case X::TypeString: return static_cast<std::string>(v);
    case X::TypeArray: {
      DoubleList l;
      for (int i = 0; i < v.size(); ++i) {
        if (v[i].getType() == X::TypeDouble) l.push_back(static_cast<double>(v[i]));
        else if (v[i].getType() == X::TypeInt) l.push_back(static_cast<int>(v[i]));
        else return Unsupported{"list of non-numbers"};
      }
      return l;
    }
    case X::TypeStruct: return Unsupported{"struct (a namespace)"};
    default: return Unsupported{"unsupported XmlRpc type"};
  }
}

// The members of an XmlRpc struct (e.g. the whole private namespace); a non-struct gives an empty map.
inline ValueMap fromXmlRpcStruct(XmlRpc::XmlRpcValue& s) {
  ValueMap m;
  if (s.getType() != XmlRpc::XmlRpcValue::TypeStruct) return m;
  for (auto it = s.begin(); it != s.end(); ++it) m[it->first] = fromXmlRpc(it->second);
  return m;
}

// Everything set under the node handle's namespace (normally the private one, "~").
inline ValueMap readNamespace(const ros::NodeHandle& nh) {
  XmlRpc::XmlRpcValue all;
  if (!nh.getParam(nh.getNamespace(), all)) return {};
  return fromXmlRpcStruct(all);
}

// Strict load of a node's private parameters; errors name the namespace ("/obstacle_map: unknown ...").
template <class P>
P loadPrivate(const Declarations<P>& decl, const ros::NodeHandle& pnh) {
  return decl.load(readNamespace(pnh), pnh.getNamespace());
}

// Before ros::init: `NODE --print-params [markdown|yaml]` prints the declarations (markdown: the docs table),
// `NODE --write-docs FILE` rewrites NODE's rows of FILE's parameter table; they return the exit code (0, or
// 2 with a message), -1 when neither flag is given (run the node).
template <class P>
int printParamsIfAsked(int argc, char** argv, const Declarations<P>& decl, const std::string& node) {
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    const std::string arg = i + 1 < argc ? argv[i + 1] : "";
    if (flag == "--print-params") {
      if (arg.empty() || arg == "markdown") {
        std::cout << "| node | parameter | type | default | meaning |\n|---|---|---|---|---|\n";
        for (const auto& row : decl.markdownRows(node)) std::cout << row << "\n";
      } else if (arg == "yaml") {
        std::cout << decl.yaml();
      } else {
        std::cerr << node << ": --print-params takes 'markdown' or 'yaml', got '" << arg << "'\n";
        return 2;
      }
      return 0;
    }
    if (flag == "--write-docs") {
      const std::string text = readFile(arg);
      const std::string updated = rewriteDocsRows(text, node, decl.markdownRows(node));
      if (updated.empty()) {
        std::cerr << node << ": " << (text.empty() ? "cannot read '" + arg + "'" : arg + " has no row of " + node)
                  << "\n";
        return 2;
      }
      std::ofstream(arg) << updated;
      std::cout << arg << ": " << decl.all().size() << " rows of " << node << "\n";
      return 0;
    }
  }
  return -1;
}

}  // namespace hf_param_check
