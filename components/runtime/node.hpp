// Node: the base of every component. It has a name and namespace, typed parameters, its own
// spdlog logger, and creates publishers, subscriptions and timers that an executor runs.
//
//   class Camera : public lookout::runtime::Node {
//    public:
//     explicit Camera(const NodeOptions& o) : Node(o) {
//       rate_ = declare_parameter<double>("rate", 30.0, {"frames per second", 0.1, 1000.0});
//       pub_ = create_publisher<sensor_msgs::msg::Image>("image_raw", "sensor_data");
//       timer_ = create_timer(std::chrono::duration<double>(1.0 / rate_), [this] { tick(); });
//     }
//   };
//   LOOKOUT_REGISTER_COMPONENT(Camera, "lookout::demo::Camera")
#pragma once

#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "components/runtime/context.hpp"
#include "components/runtime/parameters.hpp"
#include "components/runtime/publisher.hpp"
#include "components/runtime/qos.hpp"
#include "components/runtime/subscription.hpp"
#include "components/runtime/timer.hpp"

namespace lookout::runtime {

struct NodeOptions {
  std::shared_ptr<Context> context;
  std::string name;
  std::string namespace_ = "/";
  // The registered class, for messages ("lookout::demo::SyntheticCamera").
  std::string class_name;
  std::map<std::string, ParameterOverride> parameters;
  // From (as written in code, or resolved) to (resolved in the node's namespace).
  std::map<std::string, std::string> remappings;
  // QoS overrides by topic (as written in code, or resolved).
  std::map<std::string, QosProfile> qos_overrides;
  // Where the component was declared (launch file and line), for parameter errors.
  SourceLocation where;
  spdlog::level::level_enum log_level = spdlog::level::info;
};

class Node {
 public:
  explicit Node(const NodeOptions& options);
  virtual ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const { return name_; }
  const std::string& get_namespace() const { return namespace_; }
  std::string fully_qualified_name() const;
  spdlog::logger& logger() const { return *logger_; }
  const std::shared_ptr<spdlog::logger>& logger_ptr() const { return logger_; }
  const std::shared_ptr<Context>& context() const { return context_; }

  template <class T>
  T declare_parameter(const std::string& name, const T& default_value,
                      const ParameterDescriptor& descriptor = {}) {
    return parameters_.declare<T>(name, default_value, descriptor);
  }
  template <class T>
  T get_parameter(const std::string& name) const {
    return parameters_.get<T>(name);
  }
  // Throws ParameterError naming the launch file line, this component and the parameter.
  [[noreturn]] void reject_parameter(const std::string& name, const std::string& what) const {
    parameters_.reject(name, what);
  }
  ParameterStore& parameters() { return parameters_; }
  const ParameterStore& parameters() const { return parameters_; }

  // Topic names resolve against the namespace, then remappings apply.
  std::string resolve_topic_name(const std::string& name) const;
  // The launch file's override for this topic, if any, else `requested`.
  QosProfile resolve_qos(const std::string& name, const std::string& resolved,
                         const QosProfile& requested) const;

  template <class T>
  std::shared_ptr<Publisher<T>> create_publisher(const std::string& topic, const QosProfile& qos) {
    const std::string resolved = resolve_topic_name(topic);
    auto pub =
        std::make_shared<Publisher<T>>(context_, resolved, resolve_qos(topic, resolved, qos));
    logger_->debug("publishing {} on '{}' ({})", idl::TypeSupport<T>::kRosName, resolved,
                   pub->qos().describe());
    return pub;
  }
  template <class T>
  std::shared_ptr<Publisher<T>> create_publisher(const std::string& topic,
                                                 const std::string& qos_profile = "default") {
    return create_publisher<T>(topic, QosProfile::by_name(qos_profile));
  }

  // The callback takes std::shared_ptr<const T> (zero-copy), std::unique_ptr<T> (ownership)
  // or const T&. `options` sets the largest sample taken from other processes.
  template <class T, class F>
  std::shared_ptr<Subscription<T>> create_subscription(const std::string& topic,
                                                       const QosProfile& qos, F&& callback,
                                                       const SubscriptionOptions& options = {}) {
    const std::string resolved = resolve_topic_name(topic);
    auto sub = std::make_shared<Subscription<T>>(
        context_, resolved, resolve_qos(topic, resolved, qos),
        make_callback<T>(std::forward<F>(callback)), logger_, options);
    add_executable(sub);
    sub->connect(sub);
    logger_->debug("subscribed to {} on '{}' ({})", idl::TypeSupport<T>::kRosName, resolved,
                   sub->qos().describe());
    return sub;
  }
  template <class T, class F>
  std::shared_ptr<Subscription<T>> create_subscription(const std::string& topic,
                                                       const std::string& qos_profile, F&& callback,
                                                       const SubscriptionOptions& options = {}) {
    return create_subscription<T>(topic, QosProfile::by_name(qos_profile),
                                  std::forward<F>(callback), options);
  }

  std::shared_ptr<Timer> create_timer(Clock::duration period, std::function<void()> callback);
  template <class Rep, class Period>
  std::shared_ptr<Timer> create_timer(std::chrono::duration<Rep, Period> period,
                                      std::function<void()> callback) {
    return create_timer(std::chrono::duration_cast<Clock::duration>(period), std::move(callback));
  }

  // Executor interface: what this node has to run, and the guard condition of the executor
  // that runs it, which local deliveries and changes to the node trigger (0: none yet).
  std::shared_ptr<const std::vector<std::shared_ptr<Executable>>> executables() const;
  // Throws std::logic_error when another executor already runs this node.
  void attach_executor(dds_entity_t guard);
  void detach_executor(dds_entity_t guard);
  // Grows whenever the set of executables changes, so executors rebuild only then.
  uint64_t generation() const { return generation_.load(); }
  // Removes an executable (a subscription or timer no longer wanted).
  void remove_executable(const std::shared_ptr<Executable>& e);
  // Throws ParameterError for a parameter given in the launch file that no one declared.
  void check_parameters() const { parameters_.check_all_used(); }

 private:
  template <class T, class F>
  static typename Subscription<T>::Callback make_callback(F&& f) {
    if constexpr (std::is_invocable_v<F, std::shared_ptr<const T>>) {
      return typename Subscription<T>::SharedCallback(std::forward<F>(f));
    } else if constexpr (std::is_invocable_v<F, std::unique_ptr<T>>) {
      return typename Subscription<T>::UniqueCallback(std::forward<F>(f));
    } else {
      static_assert(std::is_invocable_v<F, const T&>,
                    "a subscription callback takes std::shared_ptr<const T>, "
                    "std::unique_ptr<T> or const T&");
      return typename Subscription<T>::RefCallback(std::forward<F>(f));
    }
  }
  void add_executable(const std::shared_ptr<Executable>& e);

  std::shared_ptr<Context> context_;
  std::string name_;
  std::string namespace_;
  std::map<std::string, std::string> remappings_;
  std::map<std::string, QosProfile> qos_overrides_;
  std::shared_ptr<spdlog::logger> logger_;
  ParameterStore parameters_;
  // Shared with the executables' wake functions, which may outlive the node.
  std::shared_ptr<std::atomic<dds_entity_t>> wake_target_ =
      std::make_shared<std::atomic<dds_entity_t>>(0);
  mutable std::mutex mutex_;
  std::shared_ptr<const std::vector<std::shared_ptr<Executable>>> executables_;
  std::atomic<uint64_t> generation_{0};
};

}  // namespace lookout::runtime
