#pragma once
// What a plugin exports: one extern "C" function returning its PluginInfo. The loader reads
// abi_version first and calls register_nodes only when it matches this build's kPluginAbiVersion.
//
//   void register_my_nodes(utx::graph::Registry& r) { r.add_impl(...); }  // or add_type + add_impl
//   UTEXGEN_PLUGIN("my_nodes", register_my_nodes)

#include "graph/registry.h"

namespace utx::graph {

// Bump whenever a type crossing the plugin boundary changes layout (NodeDescriptor, Registry,
// Packet, NodeContext, Params, ...): plugins built against another version must not be called.
// What each version changed: docs/architecture.md, Plugins.
inline constexpr int kPluginAbiVersion = 4;

// Layout frozen forever: abi_version stays the first member so any version can be read.
struct PluginInfo {
  int abi_version;
  const char* name;
  void (*register_nodes)(Registry& registry);
};

inline constexpr const char* kPluginEntryPoint = "utexgen_plugin";
using PluginEntryFn = const PluginInfo* (*)();

}  // namespace utx::graph

#define UTEXGEN_PLUGIN(NAME, REGISTER_FN)                                                        \
  extern "C" __attribute__((visibility("default"))) const ::utx::graph::PluginInfo* utexgen_plugin() { \
    static const ::utx::graph::PluginInfo info{::utx::graph::kPluginAbiVersion, NAME, REGISTER_FN};      \
    return &info;                                                                                \
  }
