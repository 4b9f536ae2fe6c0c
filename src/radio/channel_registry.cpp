// The channel-model registry: the list in channel_models.def, looked up by name.

#include "uabs/core/error.hpp"
#include "uabs/radio/channel.hpp"
#include "uabs/core/registry.hpp"

namespace uabs::radio {

#define UABS_CHANNEL_MODEL(f) ChannelModelInfo f();
#include "channel_models.def"
#undef UABS_CHANNEL_MODEL

const std::vector<ChannelModelInfo>& channelModelRegistry() {
  static const std::vector<ChannelModelInfo> all{
#define UABS_CHANNEL_MODEL(f) f(),
#include "channel_models.def"
#undef UABS_CHANNEL_MODEL
  };
  return all;
}

const ChannelModelInfo* findChannelModel(std::string_view name) { return findByName(channelModelRegistry(), name); }

std::string channelModelNames() { return namesOf(channelModelRegistry()); }

std::unique_ptr<ChannelModel> makeChannelModel(const ChannelConfig& config) {
  const ChannelModelInfo* m = findChannelModel(config.model);
  if (m == nullptr)
    throw ConfigError("", "radio.model",
                      "unknown channel model \"" + config.model + "\" (registered: " + channelModelNames() + ")");
  return m->make(config);
}

}  // namespace uabs::radio
