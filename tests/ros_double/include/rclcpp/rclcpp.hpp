#pragma once
/// @file rclcpp.hpp
/// A test double of the part of rclcpp's API that tread_node uses (tests/ros_double/README.md), with the
/// signatures of rclcpp (Humble .. Jazzy): Node's declare_parameter, create_publisher, create_subscription,
/// create_service, get_logger, get_clock and now; QoS and SensorDataQoS; NodeOptions with parameter
/// overrides; Time and Clock; the RCLCPP_* logging macros; init, spin, shutdown and get_logger.
///
/// There is no middleware: a publisher keeps what it was given, a subscription or service is called by the
/// test (the `test_` members, which rclcpp does not have), and the clock stands where the test sets it (as
/// a node with use_sim_time does). spin() returns at once. This lets CI compile the node's own source and
/// drive it message by message where ROS 2 is not installed; it says nothing about DDS, executors or
/// threads.

#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace rclcpp {

/// rclcpp::Time: nanoseconds of a clock.
class Time {
 public:
  explicit Time(int64_t nanoseconds = 0) : ns_(nanoseconds) {}
  int64_t nanoseconds() const { return ns_; }

 private:
  int64_t ns_;
};

/// rclcpp::Clock. The double's clock is set by the test (test_set_now), like ROS time fed by /clock.
class Clock {
 public:
  using SharedPtr = std::shared_ptr<Clock>;
  Time now() const { return Time(now_ns_); }
  void test_set_now(int64_t nanoseconds) { now_ns_ = nanoseconds; }

 private:
  int64_t now_ns_ = 0;
};

/// rclcpp::Logger, named.
class Logger {
 public:
  explicit Logger(std::string name = "") : name_(std::move(name)) {}
  const char* get_name() const { return name_.c_str(); }

 private:
  std::string name_;
};

inline Logger get_logger(const std::string& name) {
  return Logger(name);
}

/// rclcpp::Parameter: a name and a value of one of the types tread_node declares.
class Parameter {
 public:
  using Value = std::variant<bool, int64_t, double, std::string>;
  Parameter(std::string name, bool value) : name_(std::move(name)), value_(value) {}
  Parameter(std::string name, int value) : name_(std::move(name)), value_(int64_t{value}) {}
  Parameter(std::string name, int64_t value) : name_(std::move(name)), value_(value) {}
  Parameter(std::string name, double value) : name_(std::move(name)), value_(value) {}
  Parameter(std::string name, const char* value) : name_(std::move(name)), value_(std::string(value)) {}
  Parameter(std::string name, std::string value) : name_(std::move(name)), value_(std::move(value)) {}
  const std::string& get_name() const { return name_; }
  const Value& value() const { return value_; }

 private:
  std::string name_;
  Value value_;
};

/// rclcpp::NodeOptions: the parameter overrides (a launch file's or a params file's values).
class NodeOptions {
 public:
  NodeOptions& parameter_overrides(const std::vector<Parameter>& overrides) {
    overrides_ = overrides;
    return *this;
  }
  const std::vector<Parameter>& parameter_overrides() const { return overrides_; }

 private:
  std::vector<Parameter> overrides_;
};

/// rclcpp::QoS: history depth, reliability and durability.
class QoS {
 public:
  QoS(size_t history_depth) : depth_(history_depth) {}  // NOLINT: implicit, as rclcpp's
  QoS& reliable() {
    reliable_ = true;
    return *this;
  }
  QoS& best_effort() {
    reliable_ = false;
    return *this;
  }
  QoS& transient_local() {
    transient_local_ = true;
    return *this;
  }
  QoS& keep_last(size_t depth) {
    depth_ = depth;
    return *this;
  }
  QoS& durability_volatile() {
    transient_local_ = false;
    return *this;
  }
  size_t depth() const { return depth_; }
  bool test_reliable() const { return reliable_; }
  bool test_transient_local() const { return transient_local_; }

 private:
  size_t depth_;
  bool reliable_ = true;  // rmw_qos_profile_default
  bool transient_local_ = false;
};

/// rclcpp::SensorDataQoS: rmw_qos_profile_sensor_data (best effort, depth 5, volatile).
class SensorDataQoS : public QoS {
 public:
  SensorDataQoS() : QoS(5) { best_effort(); }
};

/// Base of the double's endpoints: the topic or service name and the QoS.
class EndpointBase {
 public:
  EndpointBase(std::string name, QoS qos) : name_(std::move(name)), qos_(qos) {}
  virtual ~EndpointBase() = default;
  const char* get_topic_name() const { return name_.c_str(); }
  const char* get_service_name() const { return name_.c_str(); }
  const QoS& test_qos() const { return qos_; }

 private:
  std::string name_;
  QoS qos_;
};

/// rclcpp::Publisher: keeps every message published, for the test to read.
template <class MessageT>
class Publisher : public EndpointBase {
 public:
  using SharedPtr = std::shared_ptr<Publisher<MessageT>>;
  using EndpointBase::EndpointBase;
  void publish(const MessageT& msg) { published_.push_back(msg); }
  const std::vector<MessageT>& test_published() const { return published_; }

 private:
  std::vector<MessageT> published_;
};

/// rclcpp::Subscription: the test hands it a message, which goes to the callback as a ConstSharedPtr.
template <class MessageT>
class Subscription : public EndpointBase {
 public:
  using SharedPtr = std::shared_ptr<Subscription<MessageT>>;
  using Callback = std::function<void(typename MessageT::ConstSharedPtr)>;
  Subscription(std::string topic, QoS qos, Callback callback)
      : EndpointBase(std::move(topic), qos), callback_(std::move(callback)) {}
  void test_deliver(const MessageT& msg) { callback_(std::make_shared<const MessageT>(msg)); }

 private:
  Callback callback_;
};

/// rclcpp::Service: the test calls it with a request and gets the response.
template <class ServiceT>
class Service : public EndpointBase {
 public:
  using SharedPtr = std::shared_ptr<Service<ServiceT>>;
  using Request = typename ServiceT::Request;
  using Response = typename ServiceT::Response;
  using Callback = std::function<void(const std::shared_ptr<Request>, std::shared_ptr<Response>)>;
  Service(std::string name, Callback callback)
      : EndpointBase(std::move(name), QoS(10)), callback_(std::move(callback)) {}
  Response test_call(const Request& request) {
    auto response = std::make_shared<Response>();
    callback_(std::make_shared<Request>(request), response);
    return *response;
  }

 private:
  Callback callback_;
};

namespace double_detail {

/// Every line the RCLCPP_* macros logged in this process, "LEVEL [logger]: text" (for tests to read).
inline std::vector<std::string>& logLines() {
  static std::vector<std::string> lines;
  return lines;
}
inline std::mutex& logMutex() {
  static std::mutex m;
  return m;
}

[[gnu::format(printf, 3, 4)]] inline void log(const char* level, const Logger& logger, const char* format,
                                              ...) {
  char text[4096];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  const std::string line = std::string(level) + " [" + logger.get_name() + "]: " + text;
  std::lock_guard<std::mutex> lock(logMutex());
  logLines().push_back(line);
  std::fprintf(stderr, "%s\n", line.c_str());
}

/// At most once per `period_ms` of `clock` time per call site (the call site's own `last`), as rcutils does
/// it: `last` starts at 0 and a line is logged only once `now >= last + period`, so in the first period of
/// a clock that starts at 0 (simulated time) nothing is logged.
inline bool throttleDue(int64_t& last, const Clock& clock, int64_t period_ms) {
  const int64_t now = clock.now().nanoseconds();
  if (now < last + period_ms * 1'000'000) return false;
  last = now;
  return true;
}

}  // namespace double_detail

/// rclcpp::Node: parameters, endpoints, logger and clock.
class Node {
 public:
  Node(const std::string& node_name, const NodeOptions& options = NodeOptions())
      : name_(node_name), options_(options), clock_(std::make_shared<Clock>()) {}
  virtual ~Node() = default;

  const char* get_name() const { return name_.c_str(); }
  Logger get_logger() const { return Logger(name_); }
  Clock::SharedPtr get_clock() { return clock_; }
  Time now() const { return clock_->now(); }

  /// The override's value if NodeOptions has one (of type T, else std::invalid_argument as rclcpp's
  /// InvalidParameterTypeException), otherwise the default. Declaring a name twice throws, as in rclcpp.
  template <class T>
  T declare_parameter(const std::string& name, const T& default_value) {
    using Stored = std::conditional_t<std::is_same_v<T, int>, int64_t, T>;
    for (const Parameter& p : declared_)
      if (p.get_name() == name) throw std::invalid_argument("parameter '" + name + "' declared twice");
    declared_.emplace_back(name, Stored(default_value));
    for (const Parameter& p : options_.parameter_overrides()) {
      if (p.get_name() != name) continue;
      if (const Stored* v = std::get_if<Stored>(&p.value())) return static_cast<T>(*v);
      throw std::invalid_argument("parameter '" + name + "' has the wrong type");
    }
    return default_value;
  }

  template <class MessageT>
  typename Publisher<MessageT>::SharedPtr create_publisher(const std::string& topic, const QoS& qos) {
    auto p = std::make_shared<Publisher<MessageT>>(topic, qos);
    endpoints_.emplace(topic, p);
    return p;
  }

  template <class MessageT, class CallbackT>
  typename Subscription<MessageT>::SharedPtr create_subscription(const std::string& topic, const QoS& qos,
                                                                 CallbackT&& callback) {
    auto s = std::make_shared<Subscription<MessageT>>(topic, qos, std::forward<CallbackT>(callback));
    endpoints_.emplace(topic, s);
    return s;
  }

  template <class ServiceT, class CallbackT>
  typename Service<ServiceT>::SharedPtr create_service(const std::string& service_name,
                                                       CallbackT&& callback) {
    auto s = std::make_shared<Service<ServiceT>>(service_name, std::forward<CallbackT>(callback));
    endpoints_.emplace(service_name, s);
    return s;
  }

  /// The double's: every parameter the node declared, with its default, in the order of declaration.
  const std::vector<Parameter>& test_declared() const { return declared_; }

  /// The double's: the publisher, subscription or service of that name and type the node made, or null.
  template <class EndpointT>
  std::shared_ptr<EndpointT> test_endpoint(const std::string& name) const {
    auto it = endpoints_.find(name);
    return it == endpoints_.end() ? nullptr : std::dynamic_pointer_cast<EndpointT>(it->second);
  }

 private:
  std::string name_;
  NodeOptions options_;
  Clock::SharedPtr clock_;
  std::vector<Parameter> declared_;
  std::multimap<std::string, std::shared_ptr<EndpointBase>> endpoints_;
};

inline void init(int /*argc*/, char** /*argv*/) {}
/// No executor: returns at once (the test delivers the messages itself).
inline void spin(const std::shared_ptr<Node>& /*node*/) {}
inline void shutdown() {}

}  // namespace rclcpp

#define TREAD_ROS_DOUBLE_THROTTLED(level, logger, clock, period_ms, ...)                   \
  do {                                                                                     \
    static int64_t tread_ros_double_last = 0;                                              \
    if (::rclcpp::double_detail::throttleDue(tread_ros_double_last, (clock), (period_ms))) \
      ::rclcpp::double_detail::log(level, (logger), __VA_ARGS__);                          \
  } while (0)

#define RCLCPP_DEBUG(logger, ...) ::rclcpp::double_detail::log("DEBUG", (logger), __VA_ARGS__)
#define RCLCPP_INFO(logger, ...) ::rclcpp::double_detail::log("INFO", (logger), __VA_ARGS__)
#define RCLCPP_WARN(logger, ...) ::rclcpp::double_detail::log("WARN", (logger), __VA_ARGS__)
#define RCLCPP_ERROR(logger, ...) ::rclcpp::double_detail::log("ERROR", (logger), __VA_ARGS__)
#define RCLCPP_FATAL(logger, ...) ::rclcpp::double_detail::log("FATAL", (logger), __VA_ARGS__)
#define RCLCPP_WARN_THROTTLE(logger, clock, period_ms, ...) \
  TREAD_ROS_DOUBLE_THROTTLED("WARN", logger, clock, period_ms, __VA_ARGS__)
#define RCLCPP_ERROR_THROTTLE(logger, clock, period_ms, ...) \
  TREAD_ROS_DOUBLE_THROTTLED("ERROR", logger, clock, period_ms, __VA_ARGS__)
