// pybind11 module hf_local_planner.planner_core: the same ROS-free planner the node runs.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <type_traits>

#include "hf_local_planner/planner.h"
#include "hf_local_planner/safety_sim.h"

namespace py = pybind11;
using namespace hf_local_planner;

namespace {

ParamMap to_param_map(const py::dict& d) {
  ParamMap m;
  for (auto item : d) {
    const std::string key = py::str(item.first);
    py::handle v = item.second;
    if (py::isinstance<py::bool_>(v)) m[key] = v.cast<bool>();
    else if (py::isinstance<py::int_>(v)) m[key] = static_cast<int>(v.cast<long long>());
    else if (py::isinstance<py::float_>(v)) m[key] = v.cast<double>();
    else if (py::isinstance<py::str>(v)) m[key] = v.cast<std::string>();
    else {
      // numpy scalars and the like
      try {
        m[key] = v.cast<double>();
      } catch (const py::cast_error&) {
        throw ParamError(key + ": unsupported type " + std::string(py::str(v.get_type())));
      }
    }
  }
  return m;
}

py::dict from_param_map(const ParamMap& m) {
  py::dict d;
  for (const auto& kv : m)
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (!std::is_same<T, hf_param_check::Unsupported>::value) d[py::str(kv.first)] = x;
        },
        kv.second);
  return d;
}

py::dict status_dict(const PlanStatus& st) {
  static const char* modes[] = {"idle", "velocity", "goal", "passthrough"};
  py::dict d;
  d["mode"] = st.mode;
  d["mode_name"] = modes[st.mode < 4 ? st.mode : 0];
  d["emergency_stop"] = st.emergency_stop;
  d["intervened"] = st.intervened;
  d["admissible"] = st.admissible;
  d["fallback"] = st.fallback;
  d["interventions"] = st.interventions;
  d["sampled"] = st.sampled;
  d["admissible_count"] = st.admissible_count;
  d["min_clearance"] = st.min_clearance;
  d["cycle_ms"] = st.cycle_ms;
  d["nominal"] = py::make_tuple(st.nominal_v, st.nominal_omega);
  d["reason"] = st.reason;
  d["people"] = st.people;
  return d;
}

// request: None | ('velocity', v, w) | ('goal', x, y[, yaw]) | {'v':, 'omega':} | {'x':, 'y':[, 'yaw':]}
Request parse_request(const py::object& r, double stamp) {
  if (r.is_none()) return Request();
  auto num = [](py::handle h) { return h.cast<double>(); };
  if (py::isinstance<py::dict>(r)) {
    py::dict d = r.cast<py::dict>();
    for (auto item : d) {
      const std::string k = py::str(item.first);
      if (k != "v" && k != "omega" && k != "x" && k != "y" && k != "yaw")
        throw py::value_error("request dict: unknown key '" + k + "' (use v, omega or x, y[, yaw])");
    }
    const bool vel = d.contains("v") || d.contains("omega");
    const bool goal = d.contains("x") || d.contains("y");
    if (vel == goal) throw py::value_error("request dict must hold either v, omega or x, y[, yaw]");
    if (vel) {
      if (!d.contains("v") || !d.contains("omega")) throw py::value_error("velocity request needs v and omega");
      return Request::velocity(num(d["v"]), num(d["omega"]), stamp);
    }
    if (!d.contains("x") || !d.contains("y")) throw py::value_error("goal request needs x and y");
    return Request::goal(num(d["x"]), num(d["y"]), stamp, d.contains("yaw") ? num(d["yaw"]) : NAN);
  }
  if (py::isinstance<py::tuple>(r) || py::isinstance<py::list>(r)) {
    py::sequence s = r.cast<py::sequence>();
    if (s.size() >= 1 && py::isinstance<py::str>(s[0])) {
      const std::string kind = s[0].cast<std::string>();
      if (kind == "velocity" && s.size() == 3) return Request::velocity(num(s[1]), num(s[2]), stamp);
      if (kind == "goal" && (s.size() == 3 || s.size() == 4))
        return Request::goal(num(s[1]), num(s[2]), stamp, s.size() == 4 ? num(s[3]) : NAN);
    }
  }
  throw py::value_error(
      "request must be None, ('velocity', v, omega), ('goal', x, y[, yaw]), {'v', 'omega'} or {'x', 'y'[, 'yaw']}");
}

// pose (x, y, yaw) and velocity (v, omega) sequences -> RobotState (stamp left unset)
RobotState parse_state(const py::object& pose, const py::object& velocity) {
  auto seq = [](const py::object& o, size_t n, const char* what) {
    py::sequence s = o.cast<py::sequence>();
    if (s.size() != n) throw py::value_error(std::string(what) + " must have " + std::to_string(n) + " elements");
    return s;
  };
  py::sequence ps = seq(pose, 3, "pose (x, y, yaw)");
  py::sequence vs = seq(velocity, 2, "velocity (v, omega)");
  RobotState s;
  s.x = ps[0].cast<double>();
  s.y = ps[1].cast<double>();
  s.yaw = ps[2].cast<double>();
  s.v = vs[0].cast<double>();
  s.omega = vs[1].cast<double>();
  return s;
}

class PyPlanner {
 public:
  explicit PyPlanner(const py::dict& params) : planner_(parseParams(to_param_map(params), "Planner")) {}

  // An (N, 2) -- or, with allow_z, (N, 3) -- float array from any array-like; an empty sequence gives N = 0.
  static py::array_t<double, py::array::c_style> xy_array(const py::object& o, const char* what, bool allow_z) {
    auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
    const std::string shapes = allow_z ? "(N, 2) or (N, 3)" : "(N, 2)";
    if (!arr) throw py::value_error(std::string(what) + " must be an array-like of shape " + shapes + " of floats");
    if (arr.ndim() == 1 && arr.shape(0) == 0) return py::array_t<double, py::array::c_style>(std::vector<py::ssize_t>{0, 2});
    if (arr.ndim() != 2 || (arr.shape(1) != 2 && !(allow_z && arr.shape(1) == 3)))
      throw py::value_error(std::string(what) + " must have shape " + shapes + ", got ndim=" + std::to_string(arr.ndim()));
    return arr;
  }

  void set_obstacles(const py::object& obstacles, double stamp) {
    if (obstacles.is_none()) {
      planner_.clearObstacles();
      return;
    }
    const auto arr = xy_array(obstacles, "obstacles", true);
    planner_.setObstacles(arr.data(), static_cast<size_t>(arr.shape(0)), static_cast<size_t>(arr.shape(1)), stamp);
  }

  void set_people(const py::object& people, double stamp) {
    if (people.is_none()) {
      planner_.clearPeople();
      return;
    }
    const auto arr = xy_array(people, "people (centres in odom)", false);
    std::vector<Point2> c;
    auto a = arr.unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i) c.push_back({a(i, 0), a(i, 1)});
    planner_.setPeople(c, stamp);
  }

  py::tuple plan(const py::object& pose, const py::object& velocity, const py::object& request,
                 const py::object& obstacles, double now, const py::object& odom_stamp,
                 const py::object& obstacles_stamp, const py::object& request_stamp, bool keep_obstacles,
                 const py::object& people, const py::object& people_stamp) {
    RobotState s = parse_state(pose, velocity);
    s.stamp = odom_stamp.is_none() ? now : odom_stamp.cast<double>();
    if (!keep_obstacles) set_obstacles(obstacles, obstacles_stamp.is_none() ? now : obstacles_stamp.cast<double>());
    if (!people.is_none()) set_people(people, people_stamp.is_none() ? now : people_stamp.cast<double>());
    const Request r = parse_request(request, request_stamp.is_none() ? now : request_stamp.cast<double>());
    PlanOutput o;
    {
      py::gil_scoped_release release;
      o = planner_.plan(s, r, now);
    }
    return py::make_tuple(o.v, o.omega, status_dict(o.status));
  }

  // Debugging aid: evaluate one command against the grid and navigation function of the last plan().
  py::dict evaluate(const py::object& pose, const py::object& velocity, double v, double omega,
                    const py::object& goal) const {
    const RobotState s = parse_state(pose, velocity);
    const Request r = parse_request(goal, 0.0);
    const auto e = planner_.evaluate(s, v, omega, r.kind == Request::GOAL ? &r : nullptr);
    py::dict d;
    d["admissible"] = e.admissible;
    d["contact_arc"] = e.contact_arc;
    d["stop_arc"] = e.stop_arc;
    d["min_clearance"] = e.min_clearance;
    d["time_to_contact"] = e.time_to_contact;
    d["min_goal_dist"] = e.min_goal_dist;
    d["recovering"] = e.recovering;
    d["clearance_gain"] = e.clearance_gain;
    d["end"] = py::make_tuple(e.end_x, e.end_y, e.end_yaw);
    d["horizon_pose"] = py::make_tuple(e.horizon_x, e.horizon_y);
    d["horizon_gain"] = e.horizon_gain;
    return d;
  }

  py::list rollouts() const {
    py::list out;
    for (const auto& r : planner_.rollouts()) {
      py::array_t<double> pts({static_cast<py::ssize_t>(r.points.size()), static_cast<py::ssize_t>(2)});
      auto m = pts.mutable_unchecked<2>();
      for (size_t i = 0; i < r.points.size(); ++i) {
        m(i, 0) = r.points[i].x;
        m(i, 1) = r.points[i].y;
      }
      out.append(py::make_tuple(r.v, r.omega, r.admissible, r.score, pts));
    }
    return out;
  }

  Planner planner_;
};

}  // namespace

PYBIND11_MODULE(planner_core, m) {
  m.doc() = "SAFER-style dynamic-window local planner (ROS-free core of hf_local_planner)";
  py::register_exception<ParamError>(m, "ParamError", PyExc_ValueError);

  py::class_<PyPlanner>(m, "Planner")
      .def(py::init<const py::dict&>(), py::arg("params") = py::dict(),
           "Planner(params: dict) -- keys as the node's private parameters (see docs/hf_local_planner.md); "
           "unknown keys, wrong types and bad values raise ParamError (a ValueError).")
      .def("plan", &PyPlanner::plan, py::arg("pose"), py::arg("velocity"), py::arg("request"),
           py::arg("obstacles"), py::arg("now"), py::arg("odom_stamp") = py::none(),
           py::arg("obstacles_stamp") = py::none(), py::arg("request_stamp") = py::none(),
           py::arg("keep_obstacles") = false, py::arg("people") = py::none(), py::arg("people_stamp") = py::none(),
           "plan(pose (x, y, yaw) in odom, velocity (v, omega), request, obstacles Nx2 in odom or None, now) -> "
           "(v, omega, status dict). request: None, ('velocity', v, omega), ('goal', x, y[, yaw]) or a dict. "
           "Stamps default to `now`; obstacles=None means no obstacle data (emergency stop). "
           "keep_obstacles=True reuses the obstacles set earlier (set_obstacles) and ignores `obstacles`. "
           "people: Nx2 centres of detected people in odom (nav_people_radius), None = keep the ones set before.")
      .def("evaluate", &PyPlanner::evaluate, py::arg("pose"), py::arg("velocity"), py::arg("v"), py::arg("omega"),
           py::arg("goal") = py::none(),
           "debugging: evaluate one command against the last plan()'s grid and navigation function (dict)")
      .def("set_obstacles", &PyPlanner::set_obstacles, py::arg("obstacles"), py::arg("stamp"))
      .def("set_people", &PyPlanner::set_people, py::arg("people"), py::arg("stamp"),
           "people: Nx2 centres in odom (None clears them); ignored after obstacle_timeout")
      .def_property_readonly("people_count", [](const PyPlanner& p) { return p.planner_.peopleCount(); })
      .def_property_readonly("interventions", [](const PyPlanner& p) { return p.planner_.interventions(); })
      .def_property_readonly("dropped_points", [](const PyPlanner& p) { return p.planner_.droppedPoints(); })
      .def_property_readonly("params", [](const PyPlanner& p) { return from_param_map(toMap(p.planner_.params())); })
      .def("reset_interventions", [](PyPlanner& p) { p.planner_.resetInterventions(); })
      .def("set_record_rollouts", [](PyPlanner& p, bool on) { p.planner_.setRecordRollouts(on); })
      .def("rollouts", &PyPlanner::rollouts,
           "rollouts of the last cycle (when recording): list of (v, omega, admissible, score, Kx2 points)")
      .def_property_readonly("chosen_rollout", [](const PyPlanner& p) { return p.planner_.chosenRollout(); });

  m.def("defaults", []() { return from_param_map(toMap(PlannerParams())); }, "default parameters (dict)");
  m.def("param_docs", []() {
    py::list l;
    for (const auto& d : plannerDeclarations().all())
      l.append(py::make_tuple(d.name, hf_param_check::typeName(d.type), hf_param_check::formatValue(d.default_value), d.doc));
    return l;
  }, "list of (name, type, default, doc)");
  m.def("scenario_names", []() {
    py::list l;
    for (const auto& s : sim::scenarios()) l.append(s.name);
    return l;
  });
  m.def("run_scenario", [](const std::string& name, const py::dict& params) {
    PlannerParams p = params.size() ? parseParams(to_param_map(params), "run_scenario") : sim::loop_params();
    for (const auto& s : sim::scenarios()) {
      if (s.name != name) continue;
      sim::Result r;
      {
        py::gil_scoped_release release;
        r = sim::run(s, p);
      }
      py::dict d;
      d["name"] = r.name;
      d["collisions"] = r.collisions;
      d["min_clearance"] = r.min_clearance;
      d["max_speed_ratio"] = r.max_speed_ratio;
      d["max_accel_ratio"] = r.max_accel_ratio;
      d["interventions"] = r.interventions;
      d["estops"] = r.estops;
      d["success"] = r.success;
      d["expect"] = sim::expect_name(s.expect);
      d["final"] = py::make_tuple(r.final_x, r.final_y, r.final_v);
      return d;
    }
    throw py::value_error("unknown scenario '" + name + "'");
  }, py::arg("name"), py::arg("params") = py::dict(),
  "run one closed-loop safety scenario (params: planner params; empty = the loop's defaults)");
}
