#pragma once
/// \file channel_model.hpp
/// The channel-model seam: what the env asks of an air-to-ground channel, and the registry
/// that makes one by name (`radio.model`). A model is one source file defining
/// `ChannelModelInfo f()` plus one line `UABS_CHANNEL_MODEL(f)` in src/radio/channel_models.def.
/// Al-Hourani's model (channel.hpp, the paper's Section II-B) is the only one today.
///
/// Cost: the env makes one virtual call per UABS-GUE link and step (link()); a model does
/// its set-up in its constructor and allocates nothing per call.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "uabs/core/geometry.hpp"
#include "uabs/core/rng.hpp"

namespace uabs::radio {

struct ChannelConfig;  // channel.hpp

/// Everything about one UABS-GUE link at one step (what --log-steps writes).
struct LinkSample {
  double horizontal_m = 0.0;
  double distance_m = 0.0;
  double elevation_deg = 0.0;
  double p_los = 0.0;
  bool los = false;  ///< the LoS draw (in Mean mode: p_los >= 0.5, for information only)
  double path_loss_db = 0.0;
  double snr_db = 0.0;
  double sinr_db = 0.0;  ///< with the other UABS of a co-channel fleet as interferers; = snr_db otherwise (set by the env)
  bool covered = false;  ///< eq. (1)
};

class ChannelModel {
 public:
  virtual ~ChannelModel() = default;

  /// The registered name (`radio.model`).
  virtual std::string_view name() const noexcept = 0;

  /// The link between a UABS at `uabs` (altitude `altitude_m`) and a GUE at `gue`; any
  /// random state of the link is drawn from `rng`.
  virtual LinkSample link(const Vec2& uabs, double altitude_m, const Vec2& gue, Rng& rng) const = 0;

  /// P(covered) at a horizontal distance, averaged over the model's draws (the greedy
  /// reference policy and the live view's coverage radius use it).
  virtual double coverageProbability(double horizontal_m, double altitude_m) const = 0;

  /// A 3-D distance beyond which no link is covered (bounds searches for a coverage radius).
  virtual double maxRangeM() const = 0;

  /// The configuration the model was made from, its constants resolved.
  virtual const ChannelConfig& config() const noexcept = 0;
};

/// One registered model: its `radio.model` name, a line of documentation, its factory.
struct ChannelModelInfo {
  std::string name;
  std::string doc;
  std::unique_ptr<ChannelModel> (*make)(const ChannelConfig& config) = nullptr;
};

/// Every model of this build, in channel_models.def's order.
const std::vector<ChannelModelInfo>& channelModelRegistry();

/// The model called `name`, or nullptr.
const ChannelModelInfo* findChannelModel(std::string_view name);

/// "al_hourani, ..." for messages and docs.
std::string channelModelNames();

/// The model `config.model` made from `config`; a ConfigError at radio.model when the name
/// is not registered.
std::unique_ptr<ChannelModel> makeChannelModel(const ChannelConfig& config);

}  // namespace uabs::radio
