#include "components/runtime/node.hpp"

#include <algorithm>
#include <stdexcept>

#include "components/runtime/logging.hpp"
#include "components/runtime/names.hpp"

namespace lookout::runtime {
namespace {

std::string check_node_name(const std::string& name) {
  if (name.empty()) throw std::invalid_argument("component name is empty");
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
      throw std::invalid_argument("component name '" + name +
                                  "' may hold only letters, digits and '_'");
    }
  }
  return name;
}

std::string owner_text(const NodeOptions& o) {
  std::string s = "component '" + o.name + "'";
  if (!o.class_name.empty()) s += " (" + o.class_name + ")";
  return s;
}

}  // namespace

Node::Node(const NodeOptions& options)
    : context_(options.context ? options.context : throw std::invalid_argument("no context")),
      name_(check_node_name(options.name)),
      namespace_(normalize_namespace(options.namespace_)),
      remappings_(options.remappings),
      qos_overrides_(options.qos_overrides),
      logger_(make_logger(namespace_ == "/" ? name_ : namespace_.substr(1) + "." + name_,
                          options.log_level)),
      parameters_(owner_text(options), options.parameters, options.where),
      executables_(std::make_shared<const std::vector<std::shared_ptr<Executable>>>()) {}

Node::~Node() {
  // Entities unregister themselves; the executor must have let go of this node already.
  std::lock_guard lock(mutex_);
  executables_.reset();
}

void Node::attach_executor(dds_entity_t guard) {
  dds_entity_t expected = 0;
  if (!wake_target_->compare_exchange_strong(expected, guard) && expected != guard) {
    throw std::logic_error("component '" + name_ + "' is already run by another executor");
  }
}

void Node::detach_executor(dds_entity_t guard) {
  dds_entity_t expected = guard;
  wake_target_->compare_exchange_strong(expected, 0);
}

std::string Node::fully_qualified_name() const {
  return namespace_ == "/" ? "/" + name_ : namespace_ + "/" + name_;
}

std::string Node::resolve_topic_name(const std::string& name) const {
  return remap_topic_name(name, namespace_, name_, remappings_);
}

QosProfile Node::resolve_qos(const std::string& name, const std::string& resolved,
                             const QosProfile& requested) const {
  for (const auto& [topic, qos] : qos_overrides_) {
    if (topic == name || topic == resolved) return qos;
  }
  return requested;
}

std::shared_ptr<Timer> Node::create_timer(Clock::duration period, std::function<void()> callback) {
  auto timer = std::make_shared<Timer>(period, std::move(callback));
  add_executable(timer);
  return timer;
}

void Node::add_executable(const std::shared_ptr<Executable>& e) {
  e->wake = [target = wake_target_] {
    if (const dds_entity_t guard = target->load()) dds_set_guardcondition(guard, true);
  };
  {
    std::lock_guard lock(mutex_);
    auto next = std::make_shared<std::vector<std::shared_ptr<Executable>>>(*executables_);
    next->push_back(e);
    executables_ = std::move(next);
    ++generation_;
  }
  // The executor re-reads the list (and attaches new conditions) when woken.
  e->wake();
}

void Node::remove_executable(const std::shared_ptr<Executable>& e) {
  {
    std::lock_guard lock(mutex_);
    auto next = std::make_shared<std::vector<std::shared_ptr<Executable>>>(*executables_);
    std::erase(*next, e);
    executables_ = std::move(next);
    ++generation_;
  }
  if (e->wake) e->wake();
}

std::shared_ptr<const std::vector<std::shared_ptr<Executable>>> Node::executables() const {
  std::lock_guard lock(mutex_);
  return executables_;
}

}  // namespace lookout::runtime
