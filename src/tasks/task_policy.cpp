#include "uabs/tasks/task_policy.hpp"

#include "uabs/core/error.hpp"

namespace uabs::tasks {

using config::Json;

const std::vector<std::string>& operatorOnlyTaskKeys() {
  static const std::vector<std::string> keys = {
      "traffic.sumo.binary",              // a program to run
      "traffic.sumo.extra_args",          // free SUMO arguments (--fcd-output PATH, --log PATH, ...)
      "traffic.sumo.output_dir",          // where SUMO's logs go
      "traffic.sumo.gui.screenshot_dir",  // where screenshots go
      "traffic.sumo.gui.settings_file",   // a file sumo-gui reads and may save to
      "traffic.sumo.output_additionals",  // "keep": detectors write next to their additional file
      "traffic.trace_dir",                // where traces go
      "tasks_file",                       // a file the task generator writes
  };
  return keys;
}

void rejectOperatorOnlyFields(const Json& body, const std::string& file) {
  if (!body.is_object()) return;
  for (const auto& key : operatorOnlyTaskKeys()) {
    const Json* node = &body;
    std::size_t from = 0;
    bool present = true;
    for (;;) {
      const auto dot = key.find('.', from);
      const std::string part = key.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
      if (!node->is_object() || !node->contains(part)) {
        present = false;
        break;
      }
      node = &(*node)[part];
      if (dot == std::string::npos) break;
      from = dot + 1;
    }
    // An explicit null or an empty value sets nothing.
    if (!present || node->is_null() || (node->is_string() && node->get_ref<const std::string&>().empty()) ||
        (node->is_array() && node->empty()))
      continue;
    if (key == "traffic.sumo.output_additionals" && node->is_string() && node->get_ref<const std::string&>() == "drop")
      continue;  // the default: additional files that write outputs are left out
    throw ConfigError(file, key,
                      "only the operator's configuration may set this (the serve configuration file or --set); "
                      "a task file may not name programs, output locations or free SUMO arguments "
                      "(docs/service.md, \"Security model\")");
  }
}

}  // namespace uabs::tasks
