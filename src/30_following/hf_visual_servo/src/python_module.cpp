// pybind11 module hf_visual_servo.servo_core: the same C++ core as servo_node, for the in-process harness.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "hf_visual_servo/params.h"
#include "hf_visual_servo/visual_servo.h"

namespace py = pybind11;
using hf_visual_servo::CameraModel;
using hf_visual_servo::ServoParams;
using hf_visual_servo::ServoResult;
using hf_visual_servo::VisualServo;

namespace {

// A Python dict -> the core's declarations (the same strict table as servo_node's private namespace).
ServoParams paramsFromDict(const py::dict& d) {
  hf_param_check::ValueMap values;
  for (const auto& item : d) {
    const std::string key = py::str(item.first);
    const py::handle v = item.second;
    if (py::isinstance<py::bool_>(v)) values[key] = v.cast<bool>();
    else if (py::isinstance<py::int_>(v)) values[key] = v.cast<int>();
    else if (py::isinstance<py::float_>(v)) values[key] = v.cast<double>();
    else if (py::isinstance<py::str>(v)) values[key] = v.cast<std::string>();
    else {
      try {
        values[key] = v.cast<std::vector<double>>();
      } catch (const py::cast_error&) {
        values[key] = hf_param_check::Unsupported{std::string(py::str(v.get_type().attr("__name__")))};
      }
    }
  }
  return hf_visual_servo::servoDeclarations().load(values);
}

py::object toPython(const hf_param_check::Value& v) {
  if (std::holds_alternative<bool>(v)) return py::bool_(std::get<bool>(v));
  if (std::holds_alternative<int>(v)) return py::int_(std::get<int>(v));
  if (std::holds_alternative<double>(v)) return py::float_(std::get<double>(v));
  if (std::holds_alternative<std::string>(v)) return py::str(std::get<std::string>(v));
  if (std::holds_alternative<hf_param_check::DoubleList>(v)) return py::cast(std::get<hf_param_check::DoubleList>(v));
  return py::none();
}

py::dict paramsToDict(const ServoParams& p) {
  py::dict d;
  for (const auto& kv : hf_visual_servo::servoDeclarations().toMap(p)) d[py::str(kv.first)] = toPython(kv.second);
  return d;
}

std::vector<std::string> knownParams() {
  std::vector<std::string> k = hf_visual_servo::servoDeclarations().names();
  std::sort(k.begin(), k.end());
  return k;
}

Eigen::Isometry3d toIsometry(const py::object& m) {
  std::vector<std::vector<double>> rows;
  try {
    rows = m.attr("tolist")().cast<std::vector<std::vector<double>>>();  // numpy array
  } catch (...) {
    rows = m.cast<std::vector<std::vector<double>>>();
  }
  if (rows.size() != 4) throw std::invalid_argument("camera_to_base must be 4x4");
  Eigen::Matrix4d M;
  for (int i = 0; i < 4; ++i) {
    if (rows[i].size() != 4) throw std::invalid_argument("camera_to_base must be 4x4");
    for (int j = 0; j < 4; ++j) {
      if (!std::isfinite(rows[i][j])) throw std::invalid_argument("camera_to_base has NaN/inf");
      M(i, j) = rows[i][j];
    }
  }
  Eigen::Isometry3d T;
  T.matrix() = M;
  return T;
}

struct PyServo {
  explicit PyServo(const py::dict& d) : servo(paramsFromDict(d)) {}
  ServoResult run(double bx, double by, double bw, double bh, int iw, int ih, double fx, double fy, double cx,
                  double cy, const std::string& model, const std::vector<double>& D, const py::object& c2b) {
    const CameraModel cam(model, fx, fy, cx, cy, D);  // throws ValueError on bad intrinsics
    if (c2b.is_none()) return servo.compute(bx, by, bw, bh, iw, ih, cam);
    const Eigen::Isometry3d T = toIsometry(c2b);
    return servo.compute(bx, by, bw, bh, iw, ih, cam, &T);
  }
  VisualServo servo;
};

py::dict resultToDict(const ServoResult& r) {
  using namespace pybind11::literals;
  return py::dict("ok"_a = r.ok, "reason"_a = r.reason, "v"_a = r.v, "omega"_a = r.omega, "v_law"_a = r.v_law,
                  "omega_law"_a = r.omega_law, "bearing"_a = r.bearing, "bearing_desired"_a = r.bearing_desired,
                  "alpha"_a = r.alpha, "alpha_desired"_a = r.alpha_desired, "range_estimate"_a = r.range_estimate,
                  "error_bearing"_a = r.error_bearing, "error_height"_a = r.error_height,
                  "saturated"_a = r.saturated);
}

}  // namespace

PYBIND11_MODULE(servo_core, m) {
  m.doc() = "hf_visual_servo C++ core (ViSP vpServo): box -> (v, omega) for a differential-drive base";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  py::class_<PyServo>(m, "VisualServo")
      .def(py::init<const py::dict&>(), py::arg("params") = py::dict(),
           "Strictly validated parameters (unknown key -> ValueError naming the closest key).")
      .def(
          "compute",
          [](PyServo& s, double bx, double by, double bw, double bh, int iw, int ih, double fx, double fy, double cx,
             double cy, const std::string& model, const std::vector<double>& D, const py::object& c2b) -> py::object {
            const ServoResult r = s.run(bx, by, bw, bh, iw, ih, fx, fy, cx, cy, model, D, c2b);
            if (!r.ok) return py::none();
            return py::make_tuple(r.v, r.omega);
          },
          py::arg("box_x"), py::arg("box_y"), py::arg("box_w"), py::arg("box_h"), py::arg("image_w"),
          py::arg("image_h"), py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"),
          py::arg("model") = "equidistant", py::arg("D") = std::vector<double>(), py::arg("camera_to_base") = py::none(),
          "(v, omega) in m/s, rad/s within the limits, or None when the box is unusable (NaN, empty, outside the "
          "image, too small). ValueError for bad intrinsics / model / camera_to_base.")
      .def(
          "compute_detailed",
          [](PyServo& s, double bx, double by, double bw, double bh, int iw, int ih, double fx, double fy, double cx,
             double cy, const std::string& model, const std::vector<double>& D, const py::object& c2b) {
            return resultToDict(s.run(bx, by, bw, bh, iw, ih, fx, fy, cx, cy, model, D, c2b));
          },
          py::arg("box_x"), py::arg("box_y"), py::arg("box_w"), py::arg("box_h"), py::arg("image_w"),
          py::arg("image_h"), py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"),
          py::arg("model") = "equidistant", py::arg("D") = std::vector<double>(), py::arg("camera_to_base") = py::none(),
          "dict: ok, reason, v, omega, v_law, omega_law, bearing(_desired), alpha(_desired), range_estimate, "
          "error_bearing, error_height, saturated")
      .def_property_readonly("params", [](const PyServo& s) { return paramsToDict(s.servo.params()); });
  m.def("known_params", &knownParams);
}
