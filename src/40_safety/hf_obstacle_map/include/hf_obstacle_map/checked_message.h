// Subscriptions that see the frames they cannot use. roscpp drops a frame that does not deserialize (random
// bytes, a truncated frame, another message under the same md5sum) with only a log line, so a node could not
// count or report it. Checked<M> has M's type, md5sum and definition (it connects to M's publishers exactly
// as M would) and deserializes M itself: `error` says why a frame is not an M, `msg` is valid only when
// `error` is empty. Used by obstacle_map_node and hf_local_planner's node for every subscribed topic:
//   nh.subscribe<Checked<nav_msgs::Odometry>>("odom", 5, &Node::odomCb, this);
//   void odomCb(const Checked<nav_msgs::Odometry>::ConstPtr& m) { if (!m->error.empty()) ...; use(m->msg); }
#pragma once

#include <cstdint>
#include <exception>
#include <string>

#include <ros/forwards.h>  // boost::shared_ptr
#include <ros/message_traits.h>
#include <ros/serialization.h>

namespace hf_obstacle_map {

template <class M>
struct Checked {
  typedef boost::shared_ptr<Checked<M> const> ConstPtr;
  M msg;
  std::string error;  // "" = msg is the frame's message
  uint32_t bytes = 0;  // size of the frame
};

// "<topic>: <error>" for a diagnostics line / a counter's reason.
template <class M>
std::string malformedReason(const std::string& topic, const Checked<M>& m) {
  return topic + ": " + m.error;
}

}  // namespace hf_obstacle_map

namespace ros {
namespace message_traits {
template <class M>
struct MD5Sum<hf_obstacle_map::Checked<M>> {
  static const char* value() { return MD5Sum<M>::value(); }
  static const char* value(const hf_obstacle_map::Checked<M>&) { return value(); }
};
template <class M>
struct DataType<hf_obstacle_map::Checked<M>> {
  static const char* value() { return DataType<M>::value(); }
  static const char* value(const hf_obstacle_map::Checked<M>&) { return value(); }
};
template <class M>
struct Definition<hf_obstacle_map::Checked<M>> {
  static const char* value() { return Definition<M>::value(); }
  static const char* value(const hf_obstacle_map::Checked<M>&) { return value(); }
};
}  // namespace message_traits

namespace serialization {
template <class M>
struct Serializer<hf_obstacle_map::Checked<M>> {
  template <typename Stream>
  inline static void write(Stream& stream, const hf_obstacle_map::Checked<M>& t) {
    stream.next(t.msg);
  }
  template <typename Stream>
  inline static void read(Stream& stream, hf_obstacle_map::Checked<M>& t) {
    t.bytes = stream.getLength();
    const std::string what = std::to_string(t.bytes) + "-byte message is not a " + message_traits::datatype<M>();
    try {
      stream.next(t.msg);
      if (stream.getLength() > 0)
        t.error = what + " (" + std::to_string(stream.getLength()) + " bytes left over after it)";
    } catch (const StreamOverrunException&) {
      t.error = what + " (it reads past its end)";
    } catch (const std::exception& e) {  // a length field that asks for more memory than there is
      t.error = what + " (" + e.what() + ")";
    }
    if (!t.error.empty()) t.msg = M();
  }
  inline static uint32_t serializedLength(const hf_obstacle_map::Checked<M>& t) {
    return serializationLength(t.msg);
  }
};
}  // namespace serialization
}  // namespace ros
