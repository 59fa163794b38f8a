// A stand-in for BehaviorTree.CPP 4's <behaviortree_cpp/bt_factory.h>, for tests only.
//
// BT.CPP's own headers are not installed on this machine (no Debian package, and the
// Python bindings ship the compiled library only), so tests/test_trees_cpp.py compiles the
// generated node headers against this file with `-fsyntax-only`. It declares, with BT.CPP
// 4's signatures, only what a generated header uses: the node base classes and their
// virtual methods, InputPort/OutputPort with and without defaults, PortsList, NodeConfig,
// and BehaviorTreeFactory::registerNodeType with the checks BT.CPP makes at compile time
// (a node type derives from TreeNode, is not abstract, has the (name, config) constructor
// and a static providedPorts()). It is no substitute for BT.CPP: where its real headers
// are found, the test compiles against them as well.
#pragma once

#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <utility>

namespace BT
{
using StringView = std::string_view;

enum class NodeStatus
{
  IDLE,
  RUNNING,
  SUCCESS,
  FAILURE,
  SKIPPED
};

enum class PortDirection
{
  INPUT,
  OUTPUT,
  INOUT
};

struct AnyTypeAllowed
{
};

class PortInfo
{
public:
  explicit PortInfo(PortDirection direction = PortDirection::INOUT) : direction_(direction) {}
  void setDescription(StringView description) { description_ = std::string(description); }
  void setDefault(std::string text) { default_ = std::move(text); }

private:
  PortDirection direction_;
  std::string description_;
  std::string default_;
};

using PortsList = std::unordered_map<std::string, PortInfo>;

struct NodeConfig
{
};

class TreeNode
{
public:
  TreeNode(std::string name, NodeConfig config);
  virtual ~TreeNode() = default;
  virtual void halt() = 0;

protected:
  virtual NodeStatus tick() = 0;
};

class LeafNode : public TreeNode
{
public:
  LeafNode(const std::string& name, const NodeConfig& config);
};

class ActionNodeBase : public LeafNode
{
public:
  ActionNodeBase(const std::string& name, const NodeConfig& config);
};

class SyncActionNode : public ActionNodeBase
{
public:
  SyncActionNode(const std::string& name, const NodeConfig& config);
  NodeStatus tick() override = 0;
  void halt() override final;
};

class StatefulActionNode : public ActionNodeBase
{
public:
  StatefulActionNode(const std::string& name, const NodeConfig& config);
  virtual NodeStatus onStart() = 0;
  virtual NodeStatus onRunning() = 0;
  virtual void onHalted() = 0;

protected:
  NodeStatus tick() override final;
  void halt() override final;
};

class ConditionNode : public LeafNode
{
public:
  ConditionNode(const std::string& name, const NodeConfig& config);
  void halt() override final;
};

class ControlNode : public TreeNode
{
public:
  ControlNode(const std::string& name, const NodeConfig& config);
  void halt() override;
};

class DecoratorNode : public TreeNode
{
public:
  DecoratorNode(const std::string& name, const NodeConfig& config);
  void halt() override;
};

template <typename T = AnyTypeAllowed>
[[nodiscard]] std::pair<std::string, PortInfo> InputPort(StringView name, StringView description = {})
{
  static_assert(std::is_default_constructible_v<T>, "a port type is a complete, default-constructible type");
  PortInfo info(PortDirection::INPUT);
  info.setDescription(description);
  return {std::string(name), info};
}

template <typename T = AnyTypeAllowed, typename DefaultT = T>
[[nodiscard]] std::pair<std::string, PortInfo> InputPort(StringView name, const DefaultT& default_value,
                                                         StringView description)
{
  static_assert(std::is_constructible_v<T, DefaultT> || std::is_convertible_v<DefaultT, std::string>,
                "the default of an input port converts to its type");
  static_assert(!std::is_same_v<T, AnyTypeAllowed>, "a type-agnostic port has no typed default");
  (void)default_value;
  PortInfo info(PortDirection::INPUT);
  info.setDescription(description);
  return {std::string(name), info};
}

template <typename T = AnyTypeAllowed>
[[nodiscard]] std::pair<std::string, PortInfo> OutputPort(StringView name, StringView description = {})
{
  static_assert(std::is_default_constructible_v<T>, "a port type is a complete, default-constructible type");
  PortInfo info(PortDirection::OUTPUT);
  info.setDescription(description);
  return {std::string(name), info};
}

template <typename T = AnyTypeAllowed>
[[nodiscard]] std::pair<std::string, PortInfo> OutputPort(StringView name, StringView default_value,
                                                          StringView description)
{
  // BT.CPP throws unless the default is a blackboard reference "{key}".
  PortInfo info(PortDirection::OUTPUT);
  info.setDescription(description);
  info.setDefault(std::string(default_value));
  return {std::string(name), info};
}

class BehaviorTreeFactory
{
public:
  template <typename T>
  void registerNodeType(const std::string& ID)
  {
    static_assert(std::is_base_of_v<TreeNode, T>, "a node type derives from BT::TreeNode");
    static_assert(!std::is_abstract_v<T>, "a node type declares every pure virtual of its base");
    static_assert(std::is_constructible_v<T, const std::string&, const NodeConfig&>,
                  "a node type has the constructor (const std::string&, const NodeConfig&)");
    PortsList ports = T::providedPorts();
    (void)ports;
    (void)ID;
  }
};

}  // namespace BT
